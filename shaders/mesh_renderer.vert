// mesh_renderer.vert — MeshRenderer (render/mesh_renderer.h): positions/normals from VertexBuffers, view-space
// lighting inputs, the per-vertex scalar of the shown quantity (attribute 2, e.g. the heatmap's mesh units) and
// the rig's per-vertex colour (attribute 3, when the mesh has colours: MeshBuffers::setColors) and texture
// coordinates (attribute 4, when it has a surface with them: MeshBuffers::setSurface).
#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in float aScalar;
layout(location = 3) in vec3 aColor;
layout(location = 4) in vec2 aUv;
uniform mat4 uModelView;
uniform mat4 uProjection;
uniform mat3 uNormalMatrix;
out vec3 vViewPos;
out vec3 vViewNormal;
out float vScalar;
out vec3 vColor;
out vec2 vUv;
void main() {
  vec4 p = uModelView * vec4(aPosition, 1.0);
  vViewPos = p.xyz;
  vViewNormal = uNormalMatrix * aNormal;
  vScalar = aScalar;
  vColor = aColor;
  vUv = aUv;
  gl_Position = uProjection * p;
}
