// Per-instance transforms (src/draw_list.hpp: InstanceTransform), fed as vertex attributes that
// advance once per instance: the vertex fetch path, which llvmpipe runs far faster than a shader
// storage buffer read per vertex.
layout(location = ATTR_INSTANCE_MODEL) in mat4 a_model;
layout(location = ATTR_INSTANCE_NORMAL) in vec4 a_normal0;  // w: the sign of the model's determinant
layout(location = ATTR_INSTANCE_NORMAL + 1) in vec4 a_normal1;
layout(location = ATTR_INSTANCE_NORMAL + 2) in vec4 a_normal2;

mat3 instanceNormalMatrix() { return mat3(a_normal0.xyz, a_normal1.xyz, a_normal2.xyz); }
float instanceMirror() { return a_normal0.w; }
