#version 450
// Flat Lambert shading from the triangle's screen-space derivatives, both sides lit.
layout(location = 0) in vec3 world;
layout(location = 0) out vec4 color;

void main() {
    const vec3 n = normalize(cross(dFdx(world), dFdy(world)));
    const float light = 0.25 + 0.75 * abs(dot(n, normalize(vec3(0.4, 0.6, 0.7))));
    color = vec4(light * vec3(0.95, 0.75, 0.35), 1.0);
}
