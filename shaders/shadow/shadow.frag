#version 450 core
// Depth only: the rasteriser writes Shadow.Depth.
void main() {}
