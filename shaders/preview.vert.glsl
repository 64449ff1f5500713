#version 330 core
// The 2.5-D preview: textured façade quads lit by one directional light (Lambert + ambient).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;   // xyz = face normal, w unused
layout(location = 2) in vec2 a_uv;

uniform mat4 u_mvp;

out vec3 v_normal;
out vec2 v_uv;

void main() {
    v_normal = a_color.xyz;
    v_uv = a_uv;
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
