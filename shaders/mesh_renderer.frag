// mesh_renderer.frag — MeshRenderer shading modes: 0 = lit (two lights, Blinn-Phong, two-sided), 1 = flat colour
// (wireframe overlay), 2 = scalars (a quantity's value / uScalarMax through the colour map of render/colormap.h,
// lightly lit; the error heatmap is one such quantity), 3 = tint (the lit base colour blended toward red by
// value / uScalarMax: the region of influence). Lit mode takes the albedo from the vertex colours when
// uVertexColors is 1 (the rig's materials), else uBaseColor; a range drawn with a glTF material (uMaterial 1)
// multiplies that (white without vertex colours) by its baseColorFactor and, when uTextured is 1, its base colour
// texture at vUv (glTF's COLOR_0 · factor · texture; the texture's bytes are shown as stored, like the colours).
#version 330 core
in vec3 vViewPos;
in vec3 vViewNormal;
in float vScalar;
in vec3 vColor;
in vec2 vUv;
uniform int uMode;
uniform int uVertexColors;
uniform int uMaterial;
uniform vec4 uMaterialColor;
uniform int uTextured;
uniform sampler2D uTexture;
uniform vec3 uBaseColor;
uniform float uScalarMax;
out vec4 fragColor;

// Same polynomial as render/colormap.h (turbo approximation), t in [0,1].
vec3 colormap(float t) {
  t = 0.15 + 0.85 * clamp(t, 0.0, 1.0);  // skip Turbo's dark violet end: zero error reads as bright blue
  const vec4 kR = vec4(0.13572138, 4.61539260, -42.66032258, 132.13108234);
  const vec4 kG = vec4(0.09140261, 2.19418839, 4.84296658, -14.18503333);
  const vec4 kB = vec4(0.10667330, 12.64194608, -60.58204836, 110.36276771);
  const vec2 kR2 = vec2(-152.94239396, 59.28637943);
  const vec2 kG2 = vec2(4.27729857, 2.82956604);
  const vec2 kB2 = vec2(-89.90310912, 27.34824973);
  vec4 v4 = vec4(1.0, t, t * t, t * t * t);
  vec2 v2 = v4.zw * v4.z;
  return vec3(dot(v4, kR) + dot(v2, kR2), dot(v4, kG) + dot(v2, kG2), dot(v4, kB) + dot(v2, kB2));
}

vec3 shade(vec3 albedo) {
  vec3 n = normalize(vViewNormal);
  vec3 v = normalize(-vViewPos);
  if (dot(n, v) < 0.0) n = -n;
  vec3 l1 = normalize(vec3(0.4, 0.6, 1.0));
  vec3 l2 = normalize(vec3(-0.7, -0.2, 0.5));
  float d = 0.75 * max(dot(n, l1), 0.0) + 0.3 * max(dot(n, l2), 0.0);
  float s = pow(max(dot(n, normalize(l1 + v)), 0.0), 40.0) * 0.25;
  return albedo * (0.18 + d) + vec3(s);
}

vec3 albedo() {
  vec3 a = uVertexColors == 1 ? vColor : (uMaterial == 1 ? vec3(1.0) : uBaseColor);
  if (uMaterial == 1) {
    a *= uMaterialColor.rgb;
    if (uTextured == 1) a *= texture(uTexture, vUv).rgb;
  }
  return a;
}

void main() {
  if (uMode == 1) {
    fragColor = vec4(uBaseColor, 1.0);
  } else if (uMode == 2) {
    float t = uScalarMax > 0.0 ? vScalar / uScalarMax : 0.0;
    // keep the colours readable: mostly the colour map, lightly modulated by the key light
    vec3 n = normalize(vViewNormal);
    if (dot(n, normalize(-vViewPos)) < 0.0) n = -n;
    float d = max(dot(n, normalize(vec3(0.4, 0.6, 1.0))), 0.0);
    fragColor = vec4(colormap(t) * (0.55 + 0.45 * d), 1.0);
  } else if (uMode == 3) {
    float t = uScalarMax > 0.0 ? clamp(vScalar / uScalarMax, 0.0, 1.0) : 0.0;
    fragColor = vec4(shade(mix(albedo(), vec3(0.92, 0.12, 0.08), t)), 1.0);
  } else {
    fragColor = vec4(shade(albedo()), 1.0);
  }
}
