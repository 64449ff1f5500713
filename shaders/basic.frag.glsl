#version 330 core
// Colour = vertex colour, times the texture when u_useTexture is set. u_tint multiplies all.
in vec4 v_color;
in vec2 v_uv;

uniform sampler2D u_texture;
uniform int u_useTexture;
uniform vec4 u_tint;

out vec4 o_color;

void main() {
    vec4 c = v_color;
    if (u_useTexture != 0) c *= texture(u_texture, v_uv);
    o_color = c * u_tint;
}
