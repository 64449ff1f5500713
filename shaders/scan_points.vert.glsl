#version 330 core
// Scan viewer points: positions relative to the view's render origin (float offsets, so
// georeferenced clouds do not jitter), colour chosen on the CPU per colour mode, state bits
// (1 selected, 2 hidden, 4 deleted) per point.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in float a_state;

uniform mat4 u_mvp;
uniform float u_pointSize;
uniform vec4 u_selectColor;

out vec4 v_color;

void main() {
    int state = int(a_state + 0.5);
    if ((state & 6) != 0) {
        // Hidden or deleted: outside the clip volume, so the rasteriser drops it.
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        gl_PointSize = 1.0;
        v_color = vec4(0.0);
        return;
    }
    gl_Position = u_mvp * vec4(a_position, 1.0);
    gl_PointSize = u_pointSize;
    v_color = (state & 1) != 0 ? u_selectColor : a_color;
}
