#version 330 core
in vec3 v_normal;
in vec2 v_uv;

uniform sampler2D u_texture;
uniform int u_useTexture;
uniform vec3 u_lightDir;  // towards the light, unit length

out vec4 o_color;

void main() {
    vec3 albedo = u_useTexture != 0 ? texture(u_texture, v_uv).rgb : vec3(0.8);
    float lambert = max(dot(normalize(v_normal), u_lightDir), 0.0);
    o_color = vec4(albedo * (0.45 + 0.55 * lambert), 1.0);
}
