#include "render/gl/shaders.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace sg::render {

const char* const kGrainVertexShader = R"(#version 450 core
// GRAIN_POINTS 1: one point sprite per grain (one vertex: the cheapest for the GPU's front end, which
// limits a million small instanced quads); 0: an instanced quad (a triangle strip of 4) per grain.
layout(location = 0) in vec4 centre_radius;   // m
layout(location = 1) in vec4 velocity_dev;    // m/s, free_fall_deviation
uniform vec2 u_frame_px;                      // px: the frame drawn into
uniform float u_guard_px;                     // points: the viewport reaches this far beyond the frame
flat out float v_half;                        // eye-space half side of the billboard
flat out vec3 v_centre_px;                    // points: the billboard centre in window pixels, and px per eye unit
uniform mat4 u_view, u_projection;
uniform bool u_orthographic;
uniform vec2 u_speed_range;                   // m/s
uniform bool u_highlight;
uniform float u_epsilon;
uniform vec3 u_highlight_colour;
uniform float u_dim_below;                    // m: grains whose centre is lower are drawn dimmed,
uniform float u_dim_free_above;               // and free-falling ones whose centre is higher (recycled)
uniform sampler2D u_colour_map;               // 256 × 1
out vec3 v_centre;                            // eye space
out vec3 v_position;                          // eye space point of the billboard (the sphere's front plane)
flat out float v_radius;
flat out vec3 v_colour;
flat out float v_rim;                         // 1: free-falling, drawn with a rim of the highlight colour
const vec2 kCorner[4] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(-1, 1), vec2(1, 1));
void main() {
  v_centre = (u_view * vec4(centre_radius.xyz, 1.0)).xyz;
  v_radius = centre_radius.w;
  // The billboard lies in the plane that touches the sphere's front (eye space looks down −z), so every
  // ray's hit is at or behind it: the fragment shader can declare depth_greater and the GPU keeps its
  // early depth test, which rejects the hidden layers of a packed bed before they are shaded. In
  // perspective, a ray through the sphere crosses that plane within r (1 + 2 |c_xy| / (|c_z| + r)) of
  // the centre's xy: the sphere's points lie within r of it, and the rays towards them converge on the
  // eye by at most 2 r / (|c_z| + r) of their offset |c_xy| between the sphere's back and its front.
  float grow = u_orthographic ? 1.05 : 1.05 * (1.0 + 2.0 * length(v_centre.xy) / max(abs(v_centre.z) + v_radius, 1e-30));
  v_half = v_radius * grow;
#if GRAIN_POINTS
  // A point is clipped by its centre: the viewport reaches u_guard_px (at least half the largest
  // sprite) beyond the frame on every side and the projection shrinks to match, so that a grain partly
  // in the frame is drawn; pixels outside the frame are not written.
  v_position = vec3(v_centre.xy, v_centre.z + v_radius);
  gl_Position = u_projection * vec4(v_position, 1.0);
  const vec2 viewport = u_frame_px + 2.0 * u_guard_px;
  gl_Position.xy *= u_frame_px / viewport;
  float px_per_unit = u_projection[1][1] * 0.5 * u_frame_px.y / (u_orthographic ? 1.0 : -v_position.z);
  gl_PointSize = 2.0 * v_half * px_per_unit + 1.0;  // + 1: the rasteriser may round the size down
  v_centre_px = vec3((gl_Position.xy / gl_Position.w * 0.5 + 0.5) * viewport - u_guard_px, px_per_unit);
#else
  v_position = vec3(v_centre.xy + kCorner[gl_VertexID] * v_half, v_centre.z + v_radius);
  gl_Position = u_projection * vec4(v_position, 1.0);
#endif
  float t = clamp((length(velocity_dev.xyz) - u_speed_range.x) / (u_speed_range.y - u_speed_range.x), 0.0, 1.0);
  v_colour = texture(u_colour_map, vec2((t * 255.0 + 0.5) / 256.0, 0.5)).rgb;  // the speed, always
  if (centre_radius.z < u_dim_below || (velocity_dev.w < u_epsilon && centre_radius.z > u_dim_free_above))
    v_colour *= 0.3;
  v_rim = (u_highlight && velocity_dev.w < u_epsilon) ? 1.0 : 0.0;
}
)";

const char* const kGrainFragmentShader = R"(#version 450 core
in vec3 v_centre;
in vec3 v_position;
flat in float v_half;
flat in vec3 v_centre_px;
flat in float v_radius;
flat in vec3 v_colour;
flat in float v_rim;
uniform vec3 u_highlight_colour;
uniform mat4 u_projection;
uniform bool u_orthographic;
uniform vec4 u_light;   // ambient, diffuse, specular, shininess
out vec4 frag_colour;
layout(depth_greater) out float gl_FragDepth;  // the hit is never in front of the billboard (see above)
void main() {
#if GRAIN_POINTS
  // The billboard's point under this pixel, from the window position (exact whatever size the
  // rasteriser gave the sprite).
  const vec3 position = vec3(v_position.xy + (gl_FragCoord.xy - v_centre_px.xy) / v_centre_px.z, v_position.z);
  if (any(greaterThan(abs(position.xy - v_position.xy), vec2(v_half)))) discard;  // beyond the billboard
#else
  const vec3 position = v_position;
#endif
  // The ray through this fragment: along −z (orthographic) or from the eye at the origin.
  vec3 origin = u_orthographic ? vec3(position.xy, v_centre.z + 2.0 * v_radius) : vec3(0.0);
  vec3 dir = u_orthographic ? vec3(0.0, 0.0, -1.0) : normalize(position);
  vec3 oc = origin - v_centre;
  float b = dot(oc, dir);
  float h = b * b - (dot(oc, oc) - v_radius * v_radius);
  if (h < 0.0) discard;
  vec3 hit = origin + (-b - sqrt(h)) * dir;
  vec3 n = (hit - v_centre) / v_radius;
  float nl = max(dot(n, -dir), 0.0);   // headlight: the light comes from the eye, so l = h = −dir
  vec3 c = v_colour * (u_light.x + u_light.y * nl) + vec3(u_light.z * pow(nl, u_light.w));
  // A free-falling grain keeps its speed colour inside a rim of the highlight colour (the outer 35 % of
  // its radius as seen), so that the free-fall region and the speed field read together.
  if (v_rim > 0.5 && length((hit - v_centre).xy) > 0.65 * v_radius) c = u_highlight_colour * (0.8 + 0.2 * nl);
  vec4 clip = u_projection * vec4(hit, 1.0);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
  frag_colour = vec4(c, 1.0);
}
)";

const char* const kMeshVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;  // m
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 colour;
uniform mat4 u_view, u_projection;
out vec3 v_eye_position;
out vec3 v_normal;
out vec4 v_colour;
void main() {
  vec4 eye = u_view * vec4(position, 1.0);
  v_eye_position = eye.xyz;
  v_normal = mat3(u_view) * normal;
  v_colour = colour;
  gl_Position = u_projection * eye;
}
)";

const char* const kMeshFragmentShader = R"(#version 450 core
in vec3 v_eye_position;
in vec3 v_normal;
in vec4 v_colour;
uniform bool u_orthographic;
out vec4 frag_colour;
void main() {
  vec3 l = u_orthographic ? vec3(0.0, 0.0, 1.0) : normalize(-v_eye_position);
  float nl = abs(dot(normalize(v_normal), l));   // plates are seen from both sides
  frag_colour = vec4(v_colour.rgb * (0.45 + 0.55 * nl), v_colour.a);
}
)";

const char* const kHeatMapVertexShader = R"(#version 450 core
uniform mat4 u_view, u_projection;
uniform vec3 u_origin, u_edge_u, u_edge_v;   // m
out vec2 v_uv;
const vec2 kCorner[4] = vec2[](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 1));
void main() {
  v_uv = kCorner[gl_VertexID];
  vec3 p = u_origin + v_uv.x * u_edge_u + v_uv.y * u_edge_v;
  gl_Position = u_projection * u_view * vec4(p, 1.0);
}
)";

const char* const kHeatMapFragmentShader = R"(#version 450 core
in vec2 v_uv;
uniform sampler2D u_field;
out vec4 frag_colour;
void main() {
  frag_colour = texture(u_field, v_uv);
  if (frag_colour.a == 0.0) discard;   // outside the field
  if (frag_colour.a < 1.5 / 255.0) {   // too few samples: faint grey hatching, 45 degrees, 10 px apart
    if (mod(gl_FragCoord.x + gl_FragCoord.y, 10.0) >= 1.5) discard;
    frag_colour = vec4(0.75, 0.75, 0.78, 0.45);
  }
}
)";

const char* const kOverlayVertexShader = R"(#version 450 core
layout(location = 0) in vec2 position;  // px from the top-left corner
layout(location = 1) in vec2 uv;
layout(location = 2) in vec4 colour;
uniform vec2 u_size;                     // image, px
out vec2 v_uv;
out vec4 v_colour;
void main() {
  v_uv = uv;
  v_colour = colour;
  gl_Position = vec4(position.x / u_size.x * 2.0 - 1.0, 1.0 - position.y / u_size.y * 2.0, 0.0, 1.0);
}
)";

const char* const kOverlayFragmentShader = R"(#version 450 core
in vec2 v_uv;
in vec4 v_colour;
uniform bool u_textured;
uniform sampler2D u_texture;
out vec4 frag_colour;
void main() {
  frag_colour = u_textured ? v_colour * texture(u_texture, v_uv) : v_colour;
}
)";

namespace {
GLuint compile(const GlApi& gl, const char* name, GLenum kind, const char* source) {
  const GLuint s = gl.CreateShader(kind);
  gl.ShaderSource(s, 1, &source, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    std::vector<char> log(4096);
    gl.GetShaderInfoLog(s, GLsizei(log.size()), nullptr, log.data());
    gl.DeleteShader(s);
    throw std::runtime_error(std::string(name) + (kind == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                             " shader does not compile: " + log.data());
  }
  return s;
}
}  // namespace

namespace {
// `source` with `defines` inserted after its #version line.
std::string with_defines(const char* source, const std::string& defines) {
  std::string s = source;
  if (defines.empty()) return s;
  const std::size_t eol = s.find('\n');
  return s.insert(eol == std::string::npos ? s.size() : eol + 1, defines);
}
}  // namespace

GLuint build_program(const GlApi& gl, const char* name, const char* vertex_source, const char* fragment_source,
                     const std::string& defines) {
  const GLuint vs = compile(gl, name, GL_VERTEX_SHADER, with_defines(vertex_source, defines).c_str());
  const GLuint fs = compile(gl, name, GL_FRAGMENT_SHADER, with_defines(fragment_source, defines).c_str());
  const GLuint p = gl.CreateProgram();
  gl.AttachShader(p, vs);
  gl.AttachShader(p, fs);
  gl.LinkProgram(p);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    std::vector<char> log(4096);
    gl.GetProgramInfoLog(p, GLsizei(log.size()), nullptr, log.data());
    gl.DeleteProgram(p);
    throw std::runtime_error(std::string(name) + " program does not link: " + log.data());
  }
  return p;
}

}  // namespace sg::render
