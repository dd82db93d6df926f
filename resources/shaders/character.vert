#version 330 core
// Skinning: each vertex follows up to four joints. Linear blend skinning mixes the joints'
// matrices; dual quaternion skinning (Kavan et al. 2007) mixes their rigid motions as unit
// dual quaternions, which keeps the volume of twisting and bending joints. Morph targets
// (mouth shapes, blinks) move the rest shape before skinning: each vertex has its entries in
// morphDeltas (two texels each: position delta and target index, normal delta), which add
// up weighted in target order.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in uvec4 joints;
layout(location = 3) in vec4 weights;
layout(location = 4) in uvec2 morphs; // first entry, count

uniform mat4 viewProjection;
uniform mat4 model;          // where the entity stands
uniform mat4 skinning[64];   // model space: joint transform times inverse bind
uniform int dualQuaternion;  // 1: skin with dualQuaternions instead of the matrices
uniform vec4 dualQuaternions[128]; // per joint: rotation (x y z w), then its dual part
uniform int morphing;              // 1: apply the morph targets with morphWeights
uniform samplerBuffer morphDeltas;
uniform vec4 morphWeights[64];     // per target, four to an element

out vec3 worldPosition;
out vec3 worldNormal;

vec3 rotate(vec4 q, vec3 v)
{
    return v + 2.0 * cross(q.xyz, cross(q.xyz, v) + q.w * v);
}

void main()
{
    vec3 rest = position, restNormal = normal;
    if (morphing == 1) {
        for (uint k = 0u; k < morphs.y; ++k) {
            int e = int(morphs.x + k) * 2;
            vec4 d = texelFetch(morphDeltas, e);
            int t = int(d.w);
            float w = morphWeights[t >> 2][t & 3];
            rest += w * d.xyz;
            restNormal += w * texelFetch(morphDeltas, e + 1).xyz;
        }
    }
    vec3 p, n;
    if (dualQuaternion == 1) {
        vec4 r0 = dualQuaternions[2u * joints.x];
        vec4 real = vec4(0.0), dual = vec4(0.0);
        for (int k = 0; k < 4; ++k) {
            vec4 r = dualQuaternions[2u * joints[k]], d = dualQuaternions[2u * joints[k] + 1u];
            float s = dot(r, r0) < 0.0 ? -weights[k] : weights[k]; // the shorter way round
            real += s * r;
            dual += s * d;
        }
        float len = length(real);
        real /= len;
        dual /= len;
        vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
        p = rotate(real, rest) + t;
        n = rotate(real, restNormal);
    } else {
        mat4 skin = weights.x * skinning[joints.x] + weights.y * skinning[joints.y] +
                    weights.z * skinning[joints.z] + weights.w * skinning[joints.w];
        p = (skin * vec4(rest, 1.0)).xyz;
        n = mat3(skin) * restNormal;
    }
    vec4 world = model * vec4(p, 1.0);
    worldPosition = world.xyz;
    worldNormal = normalize(mat3(model) * n);
    gl_Position = viewProjection * world;
}
