#version 330 core
// Linear blend skinning: each vertex follows up to four joints' skinning matrices.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in uvec4 joints;
layout(location = 3) in vec4 weights;

uniform mat4 viewProjection;
uniform mat4 model;          // where the entity stands
uniform mat4 skinning[64];   // model space: joint transform times inverse bind

out vec3 worldPosition;
out vec3 worldNormal;

void main()
{
    mat4 skin = weights.x * skinning[joints.x] + weights.y * skinning[joints.y] +
                weights.z * skinning[joints.z] + weights.w * skinning[joints.w];
    vec4 p = model * skin * vec4(position, 1.0);
    worldPosition = p.xyz;
    worldNormal = normalize(mat3(model) * mat3(skin) * normal);
    gl_Position = viewProjection * p;
}
