#version 330 core
// Scan viewer meshes: flat-shaded faces (a_color.xyz carries the face normal) or wireframe lines.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_uv;

uniform mat4 u_mvp;

out vec3 v_normal;

void main() {
    v_normal = a_color.xyz;
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
