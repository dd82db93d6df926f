#version 330 core
layout(location = 0) in vec2 corner;
uniform mat4 viewProjection;
uniform float extent;
out vec2 ground;
void main()
{
    ground = corner * extent;
    gl_Position = viewProjection * vec4(ground.x, 0.0, ground.y, 1.0);
}
