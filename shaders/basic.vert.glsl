#version 330 core
// Fenestra's general-purpose shader: positions transformed by u_mvp, per-vertex colour, optional
// texture (photo). Vertex layout: see render/engine.h (Vertex).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_uv;

uniform mat4 u_mvp;

out vec4 v_color;
out vec2 v_uv;

void main() {
    v_color = a_color;
    v_uv = a_uv;
    gl_Position = u_mvp * vec4(a_position, 1.0);
}
