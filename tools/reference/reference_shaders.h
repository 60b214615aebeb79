// GLSL of the llvmpipe reference renderer (reference.cpp). The surface shader is SPEC §5 written
// afresh from the specification, not translated from facet's C++ (src/shading/), so that the two
// renderers agree only where both follow the spec. The geometry shader exists only to give MSAA
// edge pixels SPEC's clamped barycentrics. The encode shader is used by `bench` alone: `render`
// encodes on the CPU, where the sRGB transfer function is exact.
#pragma once

namespace facet::reference {

// The light array size. The uniforms are plain arrays, so this bounds what one draw can light.
constexpr int kMaxLights = 16;
// Shadow map faces, all lights together (a point light's cube takes 6): MAX_SHADOW_FACES below.
constexpr int kMaxShadowFaces = 48;

// Each stage's source starts after a "#version 330 core" line (and, for the fragment shader, an
// optional "#define CLAMP_TO_TRIANGLE") that reference.cpp puts in front.
constexpr const char* kSurfaceVertexShader = R"glsl(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tangent;  // xyz: direction of increasing u; w: handedness ±1

uniform mat4 u_model;
uniform mat3 u_normal_matrix;  // inverse transpose of the model's 3x3 (SPEC §3)
uniform mat4 u_view_projection;
uniform bool u_mirrored;  // det(M) < 0

out Surface {
  vec3 world;
  vec3 normal;
  vec2 uv;
  vec4 tangent;
} v_out;

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_out.world = world.xyz;
  vec3 n = u_normal_matrix * a_normal;
  float n_length = length(n);
  v_out.normal = n_length > 0.0 ? n / n_length : n;
  v_out.uv = a_uv;
  // A tangent lies in the surface, so it moves with M itself (not the inverse transpose); a
  // mirroring M reverses the bitangent's handedness.
  vec3 t = mat3(u_model) * a_tangent.xyz;
  float t_length = length(t);
  v_out.tangent = vec4(t_length > 0.0 ? t / t_length : t, u_mirrored ? -a_tangent.w : a_tangent.w);
  gl_Position = u_view_projection * world;
  // GL's window origin is the bottom left, the image's is the top left (SPEC §4). Negating clip y
  // makes GL's row 0 the image's top row, so the fill rule's tie-break and the 4x sample pattern
  // land where SPEC §4 puts them; reading back and flipping afterwards would mirror both.
  gl_Position.y = -gl_Position.y;
}
)glsl";

// SPEC §4 shades an MSAA edge pixel at its centre with the barycentrics clamped to the triangle;
// GL would extrapolate the attributes past the edge (and `centroid` moves the point to a sample
// instead, which changes interior pixels too). This stage hands the fragment shader the
// triangle's three corners and screen-space barycentrics, so it can clamp as SPEC does.
constexpr const char* kClampGeometryShader = R"glsl(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in Surface {
  vec3 world;
  vec3 normal;
  vec2 uv;
  vec4 tangent;
} v_in[];

out Surface {
  vec3 world;
  vec3 normal;
  vec2 uv;
  vec4 tangent;
} v_out;

noperspective out vec3 g_lambda;  // screen-space barycentrics (linear in x, y)
flat out vec3 g_inv_w;
flat out mat3 g_world;  // column k: corner k
flat out mat3 g_normal;
flat out mat3x2 g_uv;
flat out mat3x4 g_tangent;
// Screen-space barycentrics only mean something when every corner is in front of the eye; a
// triangle that GL clips at the near plane with a corner behind it keeps GL's values (SPEC
// clamps to the clipped piece, whose corners this stage does not see).
flat out int g_clampable;

void main() {
  bool in_front = gl_in[0].gl_Position.w > 0.0 && gl_in[1].gl_Position.w > 0.0 &&
                  gl_in[2].gl_Position.w > 0.0;
  for (int k = 0; k < 3; ++k) {
    gl_Position = gl_in[k].gl_Position;
    v_out.world = v_in[k].world;
    v_out.normal = v_in[k].normal;
    v_out.uv = v_in[k].uv;
    v_out.tangent = v_in[k].tangent;
    g_lambda = vec3(k == 0, k == 1, k == 2);
    // The flat outputs must be written again before every vertex: EmitVertex leaves them undefined.
    for (int j = 0; j < 3; ++j) {
      g_inv_w[j] = 1.0 / gl_in[j].gl_Position.w;
      g_world[j] = v_in[j].world;
      g_normal[j] = v_in[j].normal;
      g_uv[j] = v_in[j].uv;
      g_tangent[j] = v_in[j].tangent;
    }
    g_clampable = in_front ? 1 : 0;
    EmitVertex();
  }
  EndPrimitive();
}
)glsl";

constexpr const char* kSurfaceFragmentShader = R"glsl(
#define MAX_LIGHTS 16
const float PI = 3.14159265358979;

in Surface {
  vec3 world;
  vec3 normal;
  vec2 uv;
  vec4 tangent;
} v_in;
#ifdef CLAMP_TO_TRIANGLE
noperspective in vec3 g_lambda;
flat in vec3 g_inv_w;
flat in mat3 g_world;
flat in mat3 g_normal;
flat in mat3x2 g_uv;
flat in mat3x4 g_tangent;
flat in int g_clampable;
#endif
out vec4 out_colour;

uniform vec3 u_eye;
uniform vec3 u_ambient;

// Material (SPEC §3/§5). A map that is absent contributes 1.
uniform vec3 u_kd;
uniform vec3 u_ks;
uniform vec3 u_ke;
uniform float u_ns;
uniform float u_d;
uniform bool u_has_map_kd;
uniform bool u_has_map_ks;
uniform bool u_has_map_ke;
uniform bool u_has_map_d;
uniform bool u_map_d_uses_alpha;  // the image has an alpha channel; else its red (grey) level
uniform bool u_alpha_test;
uniform sampler2D u_map_kd;
uniform sampler2D u_map_ks;
uniform sampler2D u_map_ke;
uniform sampler2D u_map_d;
uniform bool u_has_map_normal;
uniform float u_bump;  // MTL -bm: scales the tangent-plane components of the normal map
uniform sampler2D u_map_normal;

// Lights: type 0 point, 1 spot, 2 directional.
uniform int u_light_count;
uniform int u_light_type[MAX_LIGHTS];
uniform vec3 u_light_position[MAX_LIGHTS];
uniform vec3 u_light_direction[MAX_LIGHTS];  // unit, the way the light travels
uniform vec3 u_light_colour[MAX_LIGHTS];
uniform float u_light_strength[MAX_LIGHTS];  // flux (point, spot) or irradiance (directional)
uniform vec2 u_light_cone[MAX_LIGHTS];       // spot: cos outer, cos inner

// GLSL leaves smoothstep undefined for edge0 >= edge1; equal half-angles make a hard-edged cone.
float cone(float cos_outer, float cos_inner, float x) {
  if (cos_inner <= cos_outer) return x >= cos_inner ? 1.0 : 0.0;
  return smoothstep(cos_outer, cos_inner, x);
}

// Shadow maps (SPEC §5, `shadows: map`), drawn by the depth-only passes below into one 2D array
// texture: each light owns u_shadow_faces[i] consecutive layers from u_shadow_first[i] (6 for
// a point light's cube, +X −X +Y −Y +Z −Z; else 1). The faces and their matrices are facet's own
// plan (plan_shadow_map), so both renderers look through the same frusta; the depth images
// and this lookup are GL's. Texel rows are top first (the passes flip clip y), so texel (i, j)
// is the texel facet stores at depth[j * size + i].
#define MAX_SHADOW_FACES 48
uniform bool u_shadows;
uniform int u_shadow_size;
uniform sampler2DArray u_shadow_maps;
uniform int u_shadow_first[MAX_LIGHTS];
// facet's normal offset (shadow_lookup_point): the looked-up point moves along n by
// u_shadow_normal_offset texels × sin(n, l); a texel is u_shadow_texel[i] metres for a
// directional light, u_shadow_texel[i] × distance for the others.
uniform float u_shadow_texel[MAX_LIGHTS];
uniform float u_shadow_normal_offset;
uniform mat4 u_face_view_projection[MAX_SHADOW_FACES];
uniform vec3 u_face_forward[MAX_SHADOW_FACES];
uniform vec3 u_face_right[MAX_SHADOW_FACES];
uniform vec3 u_face_up[MAX_SHADOW_FACES];

// p in the face's texel space (x right, y down, in texels) and its window depth there; false
// when p is behind the face's eye or beyond its far plane (lit, as off-map taps are).
bool shadow_project(int face, vec3 p, out vec2 texel, out float depth) {
  vec4 c = u_face_view_projection[face] * vec4(p, 1.0);
  texel = vec2(0.0);
  depth = 0.0;
  if (!(c.w > 0.0)) return false;
  float inv_w = 1.0 / c.w;
  float size = float(u_shadow_size);
  texel = vec2((c.x * inv_w * 0.5 + 0.5) * size, (0.5 - c.y * inv_w * 0.5) * size);
  depth = c.z * inv_w * 0.5 + 0.5;
  return depth <= 1.0;
}

// One PCF tap: lit unless the texel holds something nearer the light than `depth`; a tap off
// the map sees no occluder.
float shadow_tap(int face, ivec2 t, float depth) {
  if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, ivec2(u_shadow_size)))) return 1.0;
  return texelFetch(u_shadow_maps, ivec3(t, face), 0).r >= depth ? 1.0 : 0.0;
}

// The cube face a direction from the light falls on: the major axis, ties to x, then y.
int cube_face_of(vec3 d) {
  vec3 a = abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0 ? 0 : 1;
  if (a.y >= a.z) return d.y >= 0.0 ? 2 : 3;
  return d.z >= 0.0 ? 4 : 5;
}

// V of SPEC §5: the fraction of the 3×3 taps around p's texel (floor of its texel position)
// that are lit. On a cube, a tap beyond the face's edge is sent as a direction from the light
// through that texel's centre, and p is compared on whichever face the direction lands on.
float shadow_visibility(int light, vec3 p) {
  int first = u_shadow_first[light];
  if (first < 0) return 1.0;
  vec2 texel;
  float depth;
  if (u_light_type[light] != 0) {
    if (!shadow_project(first, p, texel, depth)) return 1.0;
    ivec2 centre = ivec2(floor(texel));
    float sum = 0.0;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) sum += shadow_tap(first, centre + ivec2(di, dj), depth);
    return sum / 9.0;
  }
  int home = first + cube_face_of(p - u_light_position[light]);
  if (!shadow_project(home, p, texel, depth)) return 1.0;
  ivec2 centre = ivec2(floor(texel));
  float step = 2.0 / float(u_shadow_size);
  float sum = 0.0;
  for (int dj = -1; dj <= 1; ++dj) {
    for (int di = -1; di <= 1; ++di) {
      ivec2 t = centre + ivec2(di, dj);
      if (all(greaterThanEqual(t, ivec2(0))) && all(lessThan(t, ivec2(u_shadow_size)))) {
        sum += shadow_tap(home, t, depth);
        continue;
      }
      float ts = (float(t.x) + 0.5) * step - 1.0, tt = (float(t.y) + 0.5) * step - 1.0;
      vec3 tap = u_face_forward[home] + ts * u_face_right[home] - tt * u_face_up[home];
      int face = first + cube_face_of(tap);
      vec2 unused;
      float face_depth;
      if (!shadow_project(face, p, unused, face_depth)) {
        sum += 1.0;
        continue;
      }
      vec2 tap_texel;
      float tap_depth;
      shadow_project(face, u_light_position[light] + tap, tap_texel, tap_depth);
      ivec2 clamped = clamp(ivec2(floor(tap_texel)), ivec2(0), ivec2(u_shadow_size - 1));
      sum += shadow_tap(face, clamped, face_depth);
    }
  }
  return sum / 9.0;
}

void main() {
  vec3 world = v_in.world;
  vec3 normal = v_in.normal;
  vec2 uv = v_in.uv;
  vec4 tangent = v_in.tangent;
  // The LOD comes from the derivatives of the unclamped UV, which are GL's own.
  vec2 uv_dx = dFdx(v_in.uv), uv_dy = dFdy(v_in.uv);
#ifdef CLAMP_TO_TRIANGLE
  if (g_clampable != 0 && any(lessThan(g_lambda, vec3(0.0)))) {
    // Clamp in screen space, renormalise, then make the weights perspective-correct.
    vec3 lambda = max(g_lambda, vec3(0.0));
    lambda /= lambda.x + lambda.y + lambda.z;
    vec3 weighted = lambda * g_inv_w;
    vec3 b = weighted / (weighted.x + weighted.y + weighted.z);
    world = g_world * b;
    normal = g_normal * b;
    uv = g_uv * b;
    tangent = g_tangent * b;
  }
#endif
  // Every map is sampled before any discard, with explicit gradients, so the mip level is
  // defined even though the branches above may differ between the pixels of a quad.
  vec4 kd_texel = u_has_map_kd ? textureGrad(u_map_kd, uv, uv_dx, uv_dy) : vec4(1.0);
  vec3 ks_texel = u_has_map_ks ? textureGrad(u_map_ks, uv, uv_dx, uv_dy).rgb : vec3(1.0);
  vec3 ke_texel = u_has_map_ke ? textureGrad(u_map_ke, uv, uv_dx, uv_dy).rgb : vec3(1.0);
  vec4 d_texel = u_has_map_d ? textureGrad(u_map_d, uv, uv_dx, uv_dy) : vec4(1.0);
  vec3 normal_texel =
      u_has_map_normal ? textureGrad(u_map_normal, uv, uv_dx, uv_dy).rgb : vec3(0.5, 0.5, 1.0);

  // SPEC §4 alpha test: map_d, else the alpha of map_Kd, times d; cut below one half.
  if (u_alpha_test) {
    float alpha = u_has_map_d ? (u_map_d_uses_alpha ? d_texel.a : d_texel.r) : kd_texel.a;
    if (alpha * u_d < 0.5) discard;
  }

  vec3 albedo = u_kd * kd_texel.rgb;
  vec3 specular = u_ks * ks_texel;
  vec3 radiance = u_ke * ke_texel + u_ambient * albedo;

  float n_length = length(normal);
  vec3 n = n_length > 0.0 ? normal / n_length : vec3(0.0, 1.0, 0.0);
  if (u_has_map_normal) {
    // Tangent-space normal map: the frame (T, B, N) with T made perpendicular to N again
    // (interpolation tilts it) and B = ±cross(N, T); a vertex without a frame keeps N.
    vec3 t = tangent.xyz - n * dot(n, tangent.xyz);
    float t_length = length(t);
    if (t_length > 0.0) {
      t /= t_length;
      vec3 bitangent = (tangent.w < 0.0 ? -1.0 : 1.0) * cross(n, t);
      vec3 m = normal_texel * 2.0 - 1.0;
      vec3 perturbed = t * (m.x * u_bump) + bitangent * (m.y * u_bump) + n * m.z;
      float p_length = length(perturbed);
      if (p_length > 0.0) n = perturbed / p_length;
    }
  }
  // With culling off a back face is lit from the side the viewer sees (SPEC §4).
  if (!gl_FrontFacing) n = -n;
  vec3 to_eye = u_eye - world;
  float eye_distance = length(to_eye);
  vec3 v = eye_distance > 0.0 ? to_eye / eye_distance : n;

  // Normalised Blinn-Phong: (Ns+8)/(8π) keeps the lobe from reflecting more than it receives.
  float lobe_scale = (u_ns + 8.0) / (8.0 * PI);
  for (int i = 0; i < u_light_count; ++i) {
    vec3 l;
    float e;
    if (u_light_type[i] == 2) {
      l = -u_light_direction[i];
      e = u_light_strength[i];
    } else {
      vec3 d = u_light_position[i] - world;
      float r2 = dot(d, d);
      if (r2 <= 0.0) continue;
      l = d / sqrt(r2);
      // An isotropic point light of flux Φ: irradiance Φ/(4πr²) at normal incidence.
      e = u_light_strength[i] / (4.0 * PI * r2);
      if (u_light_type[i] == 1) e *= cone(u_light_cone[i].x, u_light_cone[i].y,
                                          dot(-l, u_light_direction[i]));
    }
    float n_dot_l = dot(n, l);
    if (n_dot_l <= 0.0) continue;
    if (u_shadows) {
      float texel = u_shadow_texel[i];
      if (u_light_type[i] != 2) texel *= length(u_light_position[i] - world);
      float sin_angle = sqrt(max(0.0, 1.0 - n_dot_l * n_dot_l));
      e *= shadow_visibility(i, world + n * (u_shadow_normal_offset * texel * sin_angle));
    }
    vec3 brdf = albedo / PI;
    vec3 h = l + v;
    float h_length = length(h);
    if (h_length > 0.0 && specular != vec3(0.0)) {
      float n_dot_h = max(0.0, dot(n, h / h_length));
      // pow(0, y) is undefined in GLSL for y <= 0; the limit there is 1 (as std::pow gives).
      float lobe = u_ns > 0.0 ? pow(n_dot_h, u_ns) : 1.0;
      brdf += specular * lobe_scale * lobe;
    }
    radiance += u_light_colour[i] * e * brdf * n_dot_l;
  }
  out_colour = vec4(radiance, 1.0);
}
)glsl";

// Depth-only shadow passes: one face of a light's map per pass, no face culling (both sides of a
// surface cast), the clip y flipped as in the image so that texel row 0 is the face's top row.
constexpr const char* kShadowVertexShader = R"glsl(
layout(location = 0) in vec3 a_position;
layout(location = 2) in vec2 a_uv;
uniform mat4 u_model;
uniform mat4 u_face_view_projection;
out vec2 v_uv;
void main() {
  v_uv = a_uv;
  gl_Position = u_face_view_projection * (u_model * vec4(a_position, 1.0));
  gl_Position.y = -gl_Position.y;
}
)glsl";

// The slope-scaled bias of facet's shadow passes (kShadowBias* in src/shading/shadow_map.h):
// constant + slope · max(|∂z/∂x|, |∂z/∂y|), the depth slope per texel. A plane's window depth
// is linear in x and y, so llvmpipe's quad differences are its exact slopes. Alpha-tested
// materials cut their shadows too (SPEC §4), with the main pass's rule.
constexpr const char* kShadowFragmentShader = R"glsl(
in vec2 v_uv;
uniform float u_bias_constant;
uniform float u_bias_slope;
uniform float u_d;
uniform bool u_alpha_test;
uniform bool u_has_map_kd;
uniform bool u_has_map_d;
uniform bool u_map_d_uses_alpha;
uniform sampler2D u_map_kd;
uniform sampler2D u_map_d;
void main() {
  float z = gl_FragCoord.z;
  float slope = max(abs(dFdx(z)), abs(dFdy(z)));
  vec2 uv_dx = dFdx(v_uv), uv_dy = dFdy(v_uv);
  if (u_alpha_test) {
    float alpha = u_has_map_d
                      ? (u_map_d_uses_alpha ? textureGrad(u_map_d, v_uv, uv_dx, uv_dy).a
                                            : textureGrad(u_map_d, v_uv, uv_dx, uv_dy).r)
                      : (u_has_map_kd ? textureGrad(u_map_kd, v_uv, uv_dx, uv_dy).a : 1.0);
    if (alpha * u_d < 0.5) discard;
  }
  gl_FragDepth = z + u_bias_constant + u_bias_slope * slope;
}
)glsl";

// A full-screen triangle from gl_VertexID: no vertex buffer needed.
constexpr const char* kEncodeVertexShader = R"glsl(
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)glsl";

// Exposure, clamp and the sRGB transfer function into an 8-bit target: the work facet's resolve
// stage does, so that `bench` times the same features (SPEC §9).
constexpr const char* kEncodeFragmentShader = R"glsl(
uniform sampler2D u_linear;
uniform float u_exposure;
out vec4 out_colour;
void main() {
  vec3 c = clamp(texelFetch(u_linear, ivec2(gl_FragCoord.xy), 0).rgb * u_exposure, 0.0, 1.0);
  vec3 encoded = mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055,
                     greaterThan(c, vec3(0.0031308)));
  out_colour = vec4(encoded, 1.0);
}
)glsl";

}  // namespace facet::reference
