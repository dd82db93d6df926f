#version 330 core
// A light floor with a 0.5 m grid that fades into the distance.
in vec2 ground;
uniform float extent;
out vec4 fragment;
void main()
{
    vec2 g = abs(fract(ground / 0.5 - 0.5) - 0.5) / fwidth(ground / 0.5);
    float line = 1.0 - min(min(g.x, g.y), 1.0);
    float fade = 1.0 - smoothstep(0.4 * extent, extent, length(ground));
    vec3 c = mix(vec3(0.80, 0.81, 0.83), vec3(0.62, 0.64, 0.68), line * fade);
    fragment = vec4(c, 1.0);
}
