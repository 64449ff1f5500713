#version 330 core
in vec3 v_normal;
out vec4 o_color;

uniform vec4 u_color;      // rgb + opacity
uniform int u_lit;         // 0: lines, drawn in u_color as is
uniform vec3 u_lightDir;   // towards the light, view-independent (world)

void main() {
    if (u_lit == 0) {
        o_color = u_color;
        return;
    }
    // Two-sided Lambert so faces of inconsistently oriented meshes are not black.
    float d = abs(dot(normalize(v_normal), normalize(u_lightDir)));
    o_color = vec4(u_color.rgb * (0.35 + 0.65 * d), u_color.a);
}
