// Per-instance transforms (src/draw_list.hpp: InstanceTransform), one entry per drawn instance;
// a batch's instances start at u_instanceOffset.
struct Instance {
  mat4 model;
  mat4 normal;  // upper 3x3: the normal matrix; [3][3]: the sign of the model's determinant
};
layout(std430, binding = SSBO_INSTANCES) readonly buffer Instances { Instance instances[]; };
uniform int u_instanceOffset;

Instance thisInstance() { return instances[u_instanceOffset + gl_InstanceID]; }
