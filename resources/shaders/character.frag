#version 330 core
// A soft studio light: a key light, a sky/ground hemisphere fill and a little rim.
in vec3 worldPosition;
in vec3 worldNormal;

uniform vec4 color;
uniform vec3 eye;
uniform float shininess;

out vec4 fragment;

void main()
{
    vec3 n = normalize(worldNormal);
    if (!gl_FrontFacing) n = -n; // open shells (hair, mouth) are lit from both sides
    vec3 v = normalize(eye - worldPosition);
    vec3 key = normalize(vec3(0.45, 0.8, 0.6));
    float diffuse = max(dot(n, key), 0.0);
    float hemisphere = 0.5 + 0.5 * n.y;
    vec3 ambient = mix(vec3(0.28, 0.26, 0.24), vec3(0.50, 0.53, 0.58), hemisphere);
    vec3 h = normalize(key + v);
    float specular = shininess > 0.0 ? pow(max(dot(n, h), 0.0), shininess) * 0.25 : 0.0;
    float rim = pow(1.0 - max(dot(n, v), 0.0), 3.0) * 0.15;
    vec3 c = color.rgb * (ambient + 0.75 * diffuse) + vec3(specular + rim);
    fragment = vec4(pow(c, vec3(1.0 / 1.1)), color.a);
}
