// facet_reference: the conformance oracle and benchmark peer of issue 3. It renders facet's
// scenes with OpenGL 3.3 core on Mesa's llvmpipe (EGL, surfaceless, no display), taking only the
// triangles, materials and decoded textures from facet's loaders; rasterization, interpolation,
// texture filtering, shadow maps and shading are GL's and the GLSL of reference_shaders.h (SPEC
// §4, §5). Shadow maps take only their face matrices from facet (plan_shadow_map), so both
// renderers look from the same frusta; the depth passes, bias and PCF lookup are GL's.
//
//   facet_reference render INPUT -o OUT.png [--size WxH] [--msaa 1|4] [--filter F] [--linear F]
//                          [--shadows off|map] [--shadow-map-size N]
//   facet_reference bench INPUT [--frames N] [--warmup N] [the same render options]
//
// Exit codes as facet's (SPEC §2): 2 for bad usage or input, 1 for GL failures (no llvmpipe,
// a shader that does not compile, an incomplete framebuffer).
//
// Threads: llvmpipe reads LP_NUM_THREADS from the environment; it is left to the caller (bench
// scripts set it to facet's thread count, SPEC §9). Note that LP_NUM_THREADS=0 makes llvmpipe
// rasterize synchronously on the calling thread (one core), unlike facet's `--threads 0`.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "api/scene_access.h"
#include "core/vec3_conversion.h"
#include "facet/facet.h"
#include "facet/image_file.h"
#include "pipeline/frame_plan.h"
#include "reference_shaders.h"
#include "scene/option_ranges.h"
#include "scene/scene.h"
#include "shading/shadow_map.h"

namespace facet::reference {
namespace {

// A failure of EGL or GL itself, as opposed to bad input: exit code 1.
class GlError : public std::runtime_error {
 public:
  explicit GlError(const std::string& message) : std::runtime_error(message) {}
};

void check_gl(const char* where) {
  GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw GlError(fmt::format("GL error 0x{:04x} after {}", error, where));
}

bool has_word(const char* list, const std::string& word) {
  if (!list) return false;
  std::string padded = " " + std::string(list) + " ";
  return padded.find(" " + word + " ") != std::string::npos;
}

// An EGL display and a current OpenGL 3.3 core context with no surface: everything is drawn
// into framebuffer objects.
class EglContext {
 public:
  EglContext() {
    // Environment settings that must be in place before Mesa loads. Each is only a default, so
    // a caller can still override it.
    // Texture LOD per pixel rather than per 2×2 quad, as SPEC §4 computes it.
    const char* perf = std::getenv("GALLIVM_PERF");
    std::string perf_flags = perf && *perf ? std::string(perf) + ",no_quad_lod" : "no_quad_lod";
    setenv("GALLIVM_PERF", perf_flags.c_str(), 1);
    // Mesa's software rasterizer even where a GPU driver is installed (glvnd would pick that),
    // unless FACET_REFERENCE_GPU=1 asks for the GPU's own driver: tools/gpu-check.sh times it as
    // a reference row, and then it is no oracle (the GL_RENDERER check below is skipped).
    const char* gpu_flag = std::getenv("FACET_REFERENCE_GPU");
    const bool gpu_driver = gpu_flag && std::string(gpu_flag) == "1";
    if (!gpu_driver) {
      setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
      setenv("GALLIUM_DRIVER", "llvmpipe", 0);
      const char* mesa_vendor = "/usr/share/glvnd/egl_vendor.d/50_mesa.json";
      if (std::filesystem::exists(mesa_vendor))
        setenv("__EGL_VENDOR_LIBRARY_FILENAMES", mesa_vendor, 0);
    }

    const char* client_extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) throw GlError("eglGetPlatformDisplayEXT is missing");
    if (gpu_driver) {
      // The GPU's own driver has no surfaceless platform: take its first EGL device.
      auto query_devices =
          reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      EGLDeviceEXT device = nullptr;
      EGLint devices = 0;
      if (!query_devices || !query_devices(1, &device, &devices) || devices < 1)
        throw GlError("FACET_REFERENCE_GPU=1: EGL lists no device (no GPU driver's EGL?)");
      display_ = get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
    } else {
      if (!has_word(client_extensions, "EGL_MESA_platform_surfaceless"))
        throw GlError(
            "EGL has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
      display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
      throw GlError(fmt::format("eglInitialize failed (0x{:04x})", eglGetError()));
    if (!eglBindAPI(EGL_OPENGL_API)) throw GlError("eglBindAPI(EGL_OPENGL_API) failed");

    // EGL_SURFACE_TYPE defaults to windows, which a surfaceless display has none of.
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint config_count = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &config_count) ||
        config_count < 1)
      throw GlError("no EGL config renders OpenGL");
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT)
      throw GlError(fmt::format("eglCreateContext (3.3 core) failed (0x{:04x})", eglGetError()));
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw GlError("eglMakeCurrent without a surface failed");

    renderer_ = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    version_ = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    fmt::print(stderr, "GL_RENDERER: {}\nGL_VERSION: {}\n", renderer_, version_);
    // The oracle is only an oracle on llvmpipe; a GPU driver would differ in ways SPEC does not
    // fix.
    if (!gpu_driver && renderer_.find("llvmpipe") == std::string::npos)
      throw GlError("GL_RENDERER is not llvmpipe: " + renderer_);
  }

  ~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  const std::string& renderer() const { return renderer_; }
  // "Mesa 22.3.6" from "4.5 (Core Profile) Mesa 22.3.6", or the whole GL_VERSION string.
  std::string mesa_version() const {
    size_t at = version_.find("Mesa");
    return at == std::string::npos ? version_ : version_.substr(at);
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  std::string renderer_, version_;
};

GLuint compile_shader(GLenum type, const char* source) {
  GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw GlError(std::string("shader does not compile: ") + log);
  }
  return shader;
}

// Links a program from stage bodies that reference_shaders.h writes without their #version line.
GLuint link_program(const char* vertex_body, const char* geometry_body, const char* fragment_body,
                    const char* fragment_defines = "") {
  const std::string version = "#version 330 core\n";
  std::vector<GLuint> shaders;
  shaders.push_back(compile_shader(GL_VERTEX_SHADER, (version + vertex_body).c_str()));
  if (geometry_body)
    shaders.push_back(compile_shader(GL_GEOMETRY_SHADER, (version + geometry_body).c_str()));
  shaders.push_back(
      compile_shader(GL_FRAGMENT_SHADER, (version + fragment_defines + fragment_body).c_str()));
  GLuint program = glCreateProgram();
  for (GLuint shader : shaders) glAttachShader(program, shader);
  glLinkProgram(program);
  for (GLuint shader : shaders) glDeleteShader(shader);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw GlError(std::string("program does not link: ") + log);
  }
  return program;
}

// One draw: a run of consecutive triangles of one mesh that share a material slot. Runs keep
// the file's triangle order, so equal-depth ties resolve as in facet (first drawn wins, LESS).
struct DrawRange {
  GLsizei first_index = 0;
  GLsizei index_count = 0;
  uint32_t slot = 0;
};

// A MeshGeometry in static GL buffers, uploaded once however many objects instance it.
struct GpuMesh {
  GLuint vertex_array = 0;
  GLuint buffers[5] = {0, 0, 0, 0, 0};  // positions, normals, uvs, tangents, indices
  std::vector<DrawRange> ranges;
};

struct Target {
  int width = 0, height = 0, samples = 1;
  GLuint draw_fbo = 0, colour_rb = 0, depth_rb = 0;  // multisampled when samples > 1
  GLuint resolve_fbo = 0, resolve_texture = 0;       // single-sample float image
  GLuint encode_fbo = 0, encode_rb = 0;              // bench only: the 8-bit sRGB image
};

// The scene resident in GL: buffers, textures and the programs, ready to draw frames.
class GlScene {
 public:
  // clamp_to_triangle: shade MSAA edge pixels with SPEC §4's clamped barycentrics (through a
  // geometry shader) instead of GL's extrapolation. Only partly covered pixels differ, and only
  // with MSAA, where a covered sample need not be the pixel centre.
  GlScene(const SceneData& scene, const RenderOptions& options, bool anisotropy_available,
          bool clamp_to_triangle)
      : scene_(scene),
        options_(options),
        camera_(check_frame(scene, scene.camera, options, lighting_)) {
    if (clamp_to_triangle && options.msaa > 1)
      surface_program_ = link_program(kSurfaceVertexShader, kClampGeometryShader,
                                      kSurfaceFragmentShader, "#define CLAMP_TO_TRIANGLE\n");
    else
      surface_program_ = link_program(kSurfaceVertexShader, nullptr, kSurfaceFragmentShader);
    encode_program_ = link_program(kEncodeVertexShader, nullptr, kEncodeFragmentShader);
    find_draw_uniforms();
    glGenVertexArrays(1, &empty_vertex_array_);
    upload_meshes();
    upload_textures(anisotropy_available);
    make_target();
    set_frame_uniforms();
    if (options.shadows == ShadowMode::kMap && !lighting_.lights.empty()) make_shadow_maps();
    check_gl("uploading the scene");
  }

  ~GlScene() {
    for (auto& [geometry, mesh] : meshes_) {
      glDeleteBuffers(5, mesh.buffers);
      glDeleteVertexArrays(1, &mesh.vertex_array);
    }
    glDeleteTextures(GLsizei(textures_.size()), textures_.data());
    if (target_.draw_fbo != target_.resolve_fbo) glDeleteFramebuffers(1, &target_.draw_fbo);
    glDeleteFramebuffers(1, &target_.resolve_fbo);
    glDeleteFramebuffers(1, &target_.encode_fbo);
    GLuint renderbuffers[] = {target_.colour_rb, target_.depth_rb, target_.encode_rb};
    glDeleteRenderbuffers(3, renderbuffers);
    glDeleteTextures(1, &target_.resolve_texture);
    glDeleteVertexArrays(1, &empty_vertex_array_);
    glDeleteProgram(surface_program_);
    glDeleteProgram(encode_program_);
    if (!shadow_fbos_.empty())
      glDeleteFramebuffers(GLsizei(shadow_fbos_.size()), shadow_fbos_.data());
    glDeleteTextures(1, &shadow_texture_);
    glDeleteProgram(shadow_program_);
  }
  GlScene(const GlScene&) = delete;
  GlScene& operator=(const GlScene&) = delete;

  // Draws the frame and resolves it into the single-sample float image (not yet read back).
  // The shadow maps are drawn again every frame, as facet rebuilds them (SPEC §2 `bench`),
  // unless they are cached (bench --cache-shadows, like facet's) and already drawn.
  void draw() {
    if (shadow_program_ && !(cache_shadows_ && shadow_maps_drawn_)) draw_shadow_maps();
    glBindFramebuffer(GL_FRAMEBUFFER, target_.draw_fbo);
    glViewport(0, 0, target_.width, target_.height);
    glClearColor(options_.background[0], options_.background[1], options_.background[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    if (options_.cull == CullMode::kNone) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(options_.cull == CullMode::kBack ? GL_BACK : GL_FRONT);
    }
    if (target_.samples > 1) glEnable(GL_MULTISAMPLE);
    glUseProgram(surface_program_);

    for (const Object& object : scene_.objects) {
      const GpuMesh& mesh = meshes_.at(object.geometry.get());
      glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(object.model)));
      glUniformMatrix4fv(draw_uniforms_.model, 1, GL_FALSE, glm::value_ptr(object.model));
      glUniformMatrix3fv(draw_uniforms_.normal_matrix, 1, GL_FALSE, glm::value_ptr(normal_matrix));
      // CCW in NDC is front (SPEC §4); the negated clip y turns that into CW in GL's window,
      // and a mirrored model matrix (negative determinant) flips the winding once more.
      bool mirrored = glm::determinant(glm::mat3(object.model)) < 0.0f;
      glFrontFace(mirrored ? GL_CCW : GL_CW);
      glUniform1i(draw_uniforms_.mirrored, mirrored);
      glBindVertexArray(mesh.vertex_array);
      for (const DrawRange& range : mesh.ranges) {
        set_material(scene_.materials[size_t(object.materials[range.slot])]);
        glDrawElements(GL_TRIANGLES, range.index_count, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(size_t(range.first_index) * sizeof(uint32_t)));
      }
    }

    if (target_.samples > 1) {
      // The MSAA resolve averages the float samples in linear space, before exposure and clamp.
      glBindFramebuffer(GL_READ_FRAMEBUFFER, target_.draw_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_.resolve_fbo);
      glBlitFramebuffer(0, 0, target_.width, target_.height, 0, 0, target_.width, target_.height,
                        GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
  }

  // Shadow map faces drawn each frame (all lights together); 0 with shadows off.
  int shadow_face_count() const { return int(shadow_faces_.size()); }
  // Keep the shadow maps of the first frame (the scene is static here).
  void cache_shadows() { cache_shadows_ = true; }

  // Bench only: exposure, clamp and sRGB into an 8-bit image on the GPU, as facet's resolve does.
  void encode() {
    glBindFramebuffer(GL_FRAMEBUFFER, target_.encode_fbo);
    glViewport(0, 0, target_.width, target_.height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glUseProgram(encode_program_);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, target_.resolve_texture);
    glUniform1i(glGetUniformLocation(encode_program_, "u_linear"), 0);
    glUniform1f(glGetUniformLocation(encode_program_, "u_exposure"), options_.exposure);
    glBindVertexArray(empty_vertex_array_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  // The resolved linear RGBA image, rows top first (the clip-y flip made GL's row 0 the top).
  std::vector<float> read_linear() {
    std::vector<float> rgba(size_t(target_.width) * target_.height * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target_.resolve_fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, target_.width, target_.height, GL_RGBA, GL_FLOAT, rgba.data());
    check_gl("reading the image back");
    return rgba;
  }

 private:
  GLint uniform(const char* name) const { return glGetUniformLocation(surface_program_, name); }

  // Shadow maps (SPEC §5): facet's own plan of faces (plan_shadow_maps, fitted to the same world
  // bounds) gives the matrices; the depth images are GL's, drawn into DEPTH_COMPONENT32F layers
  // of one 2D array texture (not a GL cube map: facet's faces have their own orientation and
  // its PCF its own edge rule, which the GLSL lookup follows).
  void make_shadow_maps() {
    shadow_program_ = link_program(kShadowVertexShader, nullptr, kShadowFragmentShader);
    const int size = options_.shadow_map_size;
    std::vector<ShadowMap> plans;
    plan_shadow_maps(scene_, lighting_.lights, size, plans);
    std::vector<GLint> first;
    std::vector<GLfloat> texel_sizes;
    std::vector<glm::mat4> matrices;
    std::vector<glm::vec3> forwards, rights, ups;
    for (const ShadowMap& plan : plans) {
      first.push_back(GLint(matrices.size()));
      texel_sizes.push_back(plan.texel_size);
      for (const ShadowFace& face : plan.faces) {
        matrices.push_back(face.view_projection);
        forwards.push_back(face.forward);
        rights.push_back(face.right);
        ups.push_back(face.up);
        shadow_faces_.push_back({face.view_projection, plan.type == LightType::kDirectional
                                                           ? kShadowBiasConstantOrthographic
                                                           : kShadowBiasConstantPerspective});
      }
    }
    const int faces = int(shadow_faces_.size());
    if (faces > kMaxShadowFaces)
      throw InputError(
          fmt::format("the reference renderer draws at most {} shadow map faces, the "
                      "scene's lights need {}",
                      kMaxShadowFaces, faces));
    GLint max_layers = 0;
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &max_layers);
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    if (faces > max_layers || size > max_size)
      throw InputError(
          fmt::format("{} shadow map faces of {}² exceed this GL's limits", faces, size));

    glGenTextures(1, &shadow_texture_);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_texture_);
    glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT32F, size, size, faces, 0,
                 GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    // texelFetch reads the stored depths themselves: no compare mode, no filtering, no mips.
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
    shadow_fbos_.resize(size_t(faces));
    glGenFramebuffers(faces, shadow_fbos_.data());
    for (int f = 0; f < faces; ++f) {
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbos_[size_t(f)]);
      glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, shadow_texture_, 0, f);
      glDrawBuffer(GL_NONE);
      glReadBuffer(GL_NONE);
      check_complete("a shadow map framebuffer");
    }

    glUseProgram(shadow_program_);
    shadow_uniforms_.model = glGetUniformLocation(shadow_program_, "u_model");
    shadow_uniforms_.view_projection =
        glGetUniformLocation(shadow_program_, "u_face_view_projection");
    shadow_uniforms_.bias_constant = glGetUniformLocation(shadow_program_, "u_bias_constant");
    shadow_uniforms_.d = glGetUniformLocation(shadow_program_, "u_d");
    shadow_uniforms_.alpha_test = glGetUniformLocation(shadow_program_, "u_alpha_test");
    shadow_uniforms_.has_map_kd = glGetUniformLocation(shadow_program_, "u_has_map_kd");
    shadow_uniforms_.has_map_d = glGetUniformLocation(shadow_program_, "u_has_map_d");
    shadow_uniforms_.map_d_uses_alpha = glGetUniformLocation(shadow_program_, "u_map_d_uses_alpha");
    glUniform1f(glGetUniformLocation(shadow_program_, "u_bias_slope"), kShadowBiasSlope);
    glUniform1i(glGetUniformLocation(shadow_program_, "u_map_kd"), 0);
    glUniform1i(glGetUniformLocation(shadow_program_, "u_map_d"), 3);

    glUseProgram(surface_program_);
    first.resize(size_t(kMaxLights), -1);
    texel_sizes.resize(size_t(kMaxLights), 0.0f);
    glUniform1i(uniform("u_shadows"), 1);
    glUniform1fv(uniform("u_shadow_texel"), kMaxLights, texel_sizes.data());
    glUniform1f(uniform("u_shadow_normal_offset"), kShadowNormalOffset);
    glUniform1i(uniform("u_shadow_size"), size);
    glUniform1iv(uniform("u_shadow_first"), kMaxLights, first.data());
    glUniformMatrix4fv(uniform("u_face_view_projection"), faces, GL_FALSE,
                       glm::value_ptr(matrices[0]));
    glUniform3fv(uniform("u_face_forward"), faces, glm::value_ptr(forwards[0]));
    glUniform3fv(uniform("u_face_right"), faces, glm::value_ptr(rights[0]));
    glUniform3fv(uniform("u_face_up"), faces, glm::value_ptr(ups[0]));
    check_gl("making the shadow maps");
  }

  // Every face's depth pass, objects in scene order like the image (ties keep the first drawn).
  void draw_shadow_maps() {
    const int size = options_.shadow_map_size;
    glUseProgram(shadow_program_);
    glViewport(0, 0, size, size);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_MULTISAMPLE);
    glClearDepth(1.0);
    for (size_t f = 0; f < shadow_faces_.size(); ++f) {
      glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbos_[f]);
      glClear(GL_DEPTH_BUFFER_BIT);
      glUniformMatrix4fv(shadow_uniforms_.view_projection, 1, GL_FALSE,
                         glm::value_ptr(shadow_faces_[f].view_projection));
      glUniform1f(shadow_uniforms_.bias_constant, shadow_faces_[f].bias_constant);
      for (const Object& object : scene_.objects) {
        const GpuMesh& mesh = meshes_.at(object.geometry.get());
        glUniformMatrix4fv(shadow_uniforms_.model, 1, GL_FALSE, glm::value_ptr(object.model));
        glBindVertexArray(mesh.vertex_array);
        for (const DrawRange& range : mesh.ranges) {
          set_shadow_material(scene_.materials[size_t(object.materials[range.slot])]);
          glDrawElements(
              GL_TRIANGLES, range.index_count, GL_UNSIGNED_INT,
              reinterpret_cast<const void*>(size_t(range.first_index) * sizeof(uint32_t)));
        }
      }
    }
    // The main pass reads the maps through texture unit 5 (nothing else binds it).
    glActiveTexture(GL_TEXTURE5);
    glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_texture_);
    shadow_maps_drawn_ = true;
  }

  // The alpha test's inputs only: a shadow pass writes depth, nothing is shaded.
  void set_shadow_material(const Material& m) {
    const ShadowUniforms& u = shadow_uniforms_;
    bool alpha_test = m.map_d >= 0 || m.d < 1.0f || m.alpha_test;
    glUniform1i(u.alpha_test, alpha_test);
    if (!alpha_test) return;
    glUniform1f(u.d, m.d);
    glUniform1i(u.has_map_kd, m.map_kd >= 0);
    glUniform1i(u.has_map_d, m.map_d >= 0);
    glUniform1i(u.map_d_uses_alpha, m.map_d >= 0 && scene_.textures[size_t(m.map_d)].has_alpha);
    const int maps[2][2] = {{0, m.map_kd}, {3, m.map_d}};
    for (const auto& [unit, map] : maps) {
      if (map < 0) continue;
      glActiveTexture(GLenum(GL_TEXTURE0 + unit));
      glBindTexture(GL_TEXTURE_2D, textures_[size_t(map)]);
    }
  }

  // Locations of the uniforms set per draw, looked up once: a GL application would not look
  // them up by name every frame, and `bench` should time llvmpipe, not string compares.
  struct DrawUniforms {
    GLint model, normal_matrix, mirrored, kd, ks, ke, ns, d, alpha_test, has_map[5],
        map_d_uses_alpha, bump;
  };

  void find_draw_uniforms() {
    DrawUniforms& u = draw_uniforms_;
    u.model = uniform("u_model");
    u.normal_matrix = uniform("u_normal_matrix");
    u.mirrored = uniform("u_mirrored");
    u.kd = uniform("u_kd");
    u.ks = uniform("u_ks");
    u.ke = uniform("u_ke");
    u.ns = uniform("u_ns");
    u.d = uniform("u_d");
    u.alpha_test = uniform("u_alpha_test");
    const char* has_map[5] = {"u_has_map_kd", "u_has_map_ks", "u_has_map_ke", "u_has_map_d",
                              "u_has_map_normal"};
    for (int i = 0; i < 5; ++i) u.has_map[i] = uniform(has_map[i]);
    u.map_d_uses_alpha = uniform("u_map_d_uses_alpha");
    u.bump = uniform("u_bump");
  }

  void upload_meshes() {
    for (const Object& object : scene_.objects) {
      const MeshGeometry* geometry = object.geometry.get();
      if (meshes_.count(geometry)) continue;
      GpuMesh& mesh = meshes_[geometry];
      glGenVertexArrays(1, &mesh.vertex_array);
      glBindVertexArray(mesh.vertex_array);
      glGenBuffers(5, mesh.buffers);
      auto attribute = [&](int location, GLuint buffer, int components, const void* data,
                           size_t bytes) {
        glBindBuffer(GL_ARRAY_BUFFER, buffer);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
        glEnableVertexAttribArray(GLuint(location));
        glVertexAttribPointer(GLuint(location), components, GL_FLOAT, GL_FALSE, 0, nullptr);
      };
      attribute(0, mesh.buffers[0], 3, geometry->positions.data(),
                geometry->positions.size() * sizeof(glm::vec3));
      attribute(1, mesh.buffers[1], 3, geometry->normals.data(),
                geometry->normals.size() * sizeof(glm::vec3));
      attribute(2, mesh.buffers[2], 2, geometry->uvs.data(),
                geometry->uvs.size() * sizeof(glm::vec2));
      if (geometry->tangents.size() == geometry->positions.size()) {
        attribute(3, mesh.buffers[3], 4, geometry->tangents.data(),
                  geometry->tangents.size() * sizeof(glm::vec4));
      } else {
        glVertexAttrib4f(3, 0.0f, 0.0f, 0.0f, 1.0f);  // no tangent frame: normal maps do nothing
      }
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.buffers[4]);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(geometry->indices.size() * sizeof(uint32_t)),
                   geometry->indices.data(), GL_STATIC_DRAW);
      const size_t triangles = geometry->indices.size() / 3;
      for (size_t t = 0; t < triangles; ++t) {
        uint32_t slot = geometry->triangle_material[t];
        if (mesh.ranges.empty() || mesh.ranges.back().slot != slot)
          mesh.ranges.push_back({GLsizei(t * 3), 0, slot});
        mesh.ranges.back().index_count += 3;
      }
    }
    glBindVertexArray(0);
  }

  void upload_textures(bool anisotropy_available) {
    textures_.resize(scene_.textures.size());
    if (!textures_.empty()) glGenTextures(GLsizei(textures_.size()), textures_.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    const bool mipmapped = options_.filter == TextureFilter::kTrilinear ||
                           options_.filter == TextureFilter::kAnisotropic;
    for (size_t i = 0; i < scene_.textures.size(); ++i) {
      const Texture& texture = scene_.textures[i];
      glBindTexture(GL_TEXTURE_2D, textures_[i]);
      // facet's own chain, not glGenerateMipmap, so both renderers filter the same texels. Its
      // rows are bottom first, which is GL's order too (t = 0 is the first row uploaded).
      const int levels = mipmapped ? int(texture.levels.size()) : 1;
      for (int level = 0; level < levels; ++level) {
        const TextureLevel& l = texture.levels[size_t(level)];
        glTexImage2D(GL_TEXTURE_2D, level, GL_RGBA32F, l.width, l.height, 0, GL_RGBA, GL_FLOAT,
                     l.texels.data());
      }
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, levels - 1);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
      GLint min_filter = GL_LINEAR_MIPMAP_LINEAR, mag_filter = GL_LINEAR;
      if (options_.filter == TextureFilter::kNearest) min_filter = mag_filter = GL_NEAREST;
      if (options_.filter == TextureFilter::kBilinear) min_filter = GL_LINEAR;
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, mag_filter);
      if (options_.filter == TextureFilter::kAnisotropic && anisotropy_available)
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY, float(options_.anisotropy));
    }
  }

  void make_target() {
    Target& t = target_;
    t.width = options_.width * options_.ssaa;
    t.height = options_.height * options_.ssaa;
    t.samples = options_.msaa;

    glGenTextures(1, &t.resolve_texture);
    glBindTexture(GL_TEXTURE_2D, t.resolve_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, t.width, t.height, 0, GL_RGBA, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glGenFramebuffers(1, &t.resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t.resolve_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.resolve_texture,
                           0);

    glGenRenderbuffers(1, &t.depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, t.depth_rb);
    if (t.samples > 1) {
      // A float colour target, so each sample keeps its unclamped linear value until the
      // resolve (an 8-bit sRGB MSAA target would clamp every sample before the average).
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, t.samples, GL_DEPTH_COMPONENT32F, t.width,
                                       t.height);
      glGenRenderbuffers(1, &t.colour_rb);
      glBindRenderbuffer(GL_RENDERBUFFER, t.colour_rb);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, t.samples, GL_RGBA32F, t.width, t.height);
      glGenFramebuffers(1, &t.draw_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, t.draw_fbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour_rb);
      GLint samples = 0;
      glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &samples);
      if (samples != t.samples)
        throw GlError(fmt::format("asked for {} samples, llvmpipe gave {}", t.samples, samples));
    } else {
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, t.width, t.height);
      t.draw_fbo = t.resolve_fbo;  // draw straight into the float image
      glBindFramebuffer(GL_FRAMEBUFFER, t.draw_fbo);
    }
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth_rb);
    check_complete("the draw framebuffer");
    if (t.draw_fbo != t.resolve_fbo) {
      glBindFramebuffer(GL_FRAMEBUFFER, t.resolve_fbo);
      check_complete("the resolve framebuffer");
    }

    glGenRenderbuffers(1, &t.encode_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, t.encode_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, t.width, t.height);
    glGenFramebuffers(1, &t.encode_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, t.encode_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.encode_rb);
    check_complete("the encode framebuffer");
  }

  static void check_complete(const char* what) {
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw GlError(fmt::format("{} is incomplete (0x{:04x})", what, status));
  }

  // The camera exactly as facet's frame plan builds it (camera_view), multiplied on the CPU so
  // both renderers start from the same float matrix.
  void set_frame_uniforms() {
    const glm::vec3 eye = to_glm_vec3(camera_.position);
    FrameView view = camera_view(camera_, options_);
    // camera_view's grid is the supersampled one; only the matrix is wanted here.
    const glm::mat4 view_projection = view.view_projection;

    glUseProgram(surface_program_);
    glUniformMatrix4fv(uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
    glUniform3fv(uniform("u_eye"), 1, glm::value_ptr(eye));
    glUniform3fv(uniform("u_ambient"), 1, glm::value_ptr(lighting_.ambient));
    glUniform1i(uniform("u_map_kd"), 0);
    glUniform1i(uniform("u_map_ks"), 1);
    glUniform1i(uniform("u_map_ke"), 2);
    glUniform1i(uniform("u_map_d"), 3);
    glUniform1i(uniform("u_map_normal"), 4);
    // A sampler of another type must not share unit 0 with the 2D maps, even when unused.
    glUniform1i(uniform("u_shadow_maps"), 5);
    glUniform1i(uniform("u_shadows"), 0);

    if (lighting_.lights.size() > size_t(kMaxLights))
      throw InputError(
          fmt::format("the reference renderer lights at most {} lights, the frame has {}",
                      kMaxLights, lighting_.lights.size()));
    const int count = int(lighting_.lights.size());
    std::vector<GLint> types;
    std::vector<glm::vec3> positions, directions, colours;
    std::vector<float> strengths;
    std::vector<glm::vec2> cones;
    for (const Light& light : lighting_.lights) {
      types.push_back(light.type == LightType::kPoint ? 0 : light.type == LightType::kSpot ? 1 : 2);
      positions.push_back(light.position);
      directions.push_back(light.direction);
      colours.push_back(light.color);
      strengths.push_back(light.type == LightType::kDirectional ? light.irradiance : light.power);
      cones.push_back({light.cos_outer, light.cos_inner});
    }
    glUniform1i(uniform("u_light_count"), count);
    if (count > 0) {
      glUniform1iv(uniform("u_light_type"), count, types.data());
      glUniform3fv(uniform("u_light_position"), count, glm::value_ptr(positions[0]));
      glUniform3fv(uniform("u_light_direction"), count, glm::value_ptr(directions[0]));
      glUniform3fv(uniform("u_light_colour"), count, glm::value_ptr(colours[0]));
      glUniform1fv(uniform("u_light_strength"), count, strengths.data());
      glUniform2fv(uniform("u_light_cone"), count, glm::value_ptr(cones[0]));
    }
  }

  void set_material(const Material& m) {
    const DrawUniforms& u = draw_uniforms_;
    glUniform3fv(u.kd, 1, glm::value_ptr(m.kd));
    glUniform3fv(u.ks, 1, glm::value_ptr(m.ks));
    glUniform3fv(u.ke, 1, glm::value_ptr(m.ke));
    glUniform1f(u.ns, m.ns);
    glUniform1f(u.d, m.d);
    glUniform1i(u.alpha_test, m.map_d >= 0 || m.d < 1.0f || m.alpha_test);
    glUniform1f(u.bump, m.bump_multiplier);
    // Texture units 0..4 hold map_Kd, map_Ks, map_Ke, map_d and the normal map.
    const int maps[5] = {m.map_kd, m.map_ks, m.map_ke, m.map_d, m.map_normal};
    for (int unit = 0; unit < 5; ++unit) {
      glUniform1i(u.has_map[unit], maps[unit] >= 0);
      if (maps[unit] < 0) continue;
      glActiveTexture(GLenum(GL_TEXTURE0 + unit));
      glBindTexture(GL_TEXTURE_2D, textures_[size_t(maps[unit])]);
    }
    // map_d's mask is its alpha where the image has an alpha channel, else its grey level.
    glUniform1i(u.map_d_uses_alpha, m.map_d >= 0 && scene_.textures[size_t(m.map_d)].has_alpha);
  }

  const SceneData& scene_;
  const RenderOptions& options_;
  // Declared in this order: the camera's initialiser fills lighting_.
  FrameLighting lighting_;  // the scene's lights and the rig's, as facet's frame plan makes them
  const Camera camera_;     // facet's frame camera: its fitted depth range included
  GLuint surface_program_ = 0, encode_program_ = 0, empty_vertex_array_ = 0;
  std::map<const MeshGeometry*, GpuMesh> meshes_;
  std::vector<GLuint> textures_;
  Target target_;
  DrawUniforms draw_uniforms_{};

  struct ShadowPass {
    glm::mat4 view_projection;
    float bias_constant;
  };
  struct ShadowUniforms {
    GLint model, view_projection, bias_constant, d, alpha_test, has_map_kd, has_map_d,
        map_d_uses_alpha;
  };
  GLuint shadow_program_ = 0, shadow_texture_ = 0;
  std::vector<GLuint> shadow_fbos_;  // one per face, each a layer of shadow_texture_
  std::vector<ShadowPass> shadow_faces_;
  bool cache_shadows_ = false, shadow_maps_drawn_ = false;
  ShadowUniforms shadow_uniforms_{};
};

// ---- command line ----------------------------------------------------------------------------

struct Flags {
  std::string input;
  std::optional<std::string> size, filter, cull, shadows, edge_attributes;
  std::optional<int> msaa, ssaa, anisotropy, shadow_map_size;
  std::optional<float> exposure;
};

void add_flags(CLI::App& app, Flags& f) {
  app.add_option("INPUT", f.input,
                 "scene (.json), model (.obj), or \"demo\" for the built-in scene")
      ->required();
  app.add_option("--size", f.size, "image size WxH");
  app.add_option("--msaa", f.msaa, "MSAA samples per pixel: 1 or 4 (all llvmpipe offers)");
  app.add_option("--ssaa", f.ssaa, "supersampling: N×N samples per pixel, averaged on the CPU");
  app.add_option("--filter", f.filter, "texture filter: " + enum_name_list<TextureFilter>());
  app.add_option("--anisotropy", f.anisotropy,
                 "maximum anisotropy (" + kAnisotropy.range.describe() + ")");
  app.add_option("--cull", f.cull, "face culling: " + enum_name_list<CullMode>());
  app.add_option("--shadows", f.shadows, "shadows: off or map (ray is facet's alone)");
  app.add_option("--shadow-map-size", f.shadow_map_size, "shadow map texels on a side");
  app.add_option("--edge-attributes", f.edge_attributes,
                 "MSAA edge pixels: spec (barycentrics clamped to the triangle, SPEC §4; the "
                 "default of render) or gl (GL's extrapolation; the default of bench)");
  app.add_option("--exposure", f.exposure, "exposure multiplier before the sRGB encode");
}

template <typename Enum>
Enum parse_choice(const std::string& text, const char* flag,
                  std::initializer_list<std::pair<const char*, Enum>> names) {
  for (const auto& [name, value] : names)
    if (text == name) return value;
  throw InputError(fmt::format("{} does not accept \"{}\"", flag, text));
}

Scene load_scene(const Flags& f) {
  Scene scene =
      f.input == "demo" && !std::filesystem::exists(f.input) ? Scene::demo() : Scene::load(f.input);
  for (const std::string& warning : scene.info().warnings)
    fmt::print(stderr, "warning: {}\n", warning);
  RenderOptions& o = scene.options();
  if (f.size) {
    int w = 0, h = 0;
    char extra;
    if (std::sscanf(f.size->c_str(), "%dx%d%c", &w, &h, &extra) != 2)
      throw InputError("--size expects WxH, not \"" + *f.size + "\"");
    o.width = w;
    o.height = h;
  }
  if (f.msaa) o.msaa = *f.msaa;
  if (f.ssaa) o.ssaa = *f.ssaa;
  if (f.anisotropy) o.anisotropy = *f.anisotropy;
  if (f.exposure) o.exposure = *f.exposure;
  if (f.shadow_map_size) o.shadow_map_size = *f.shadow_map_size;
  if (f.filter) o.filter = parse_enum<TextureFilter>(*f.filter, "--filter");
  if (f.cull) o.cull = parse_enum<CullMode>(*f.cull, "--cull");
  if (f.shadows) o.shadows = parse_enum<ShadowMode>(*f.shadows, "--shadows");
  // facet's ranges, then llvmpipe's narrower ones.
  validate_option_ranges(o, SceneAccess::data(scene).limits);
  if (o.msaa != 1 && o.msaa != 4)
    throw InputError(fmt::format("msaa {}: llvmpipe offers only 1 or 4 samples per pixel", o.msaa));
  if (o.ssaa > 8) throw InputError("ssaa must be in 1..8");
  if (o.shadows == ShadowMode::kRay)
    throw InputError("shadows: ray is not drawn by the reference renderer (use map or off)");
  return scene;
}

// Whether MSAA edge pixels clamp their barycentrics as SPEC §4 says (render's default) or use
// GL's own extrapolated centre values (bench's default: what a GL application would draw, with
// no geometry shader, so that llvmpipe is timed on its usual path).
bool clamp_to_triangle(const Flags& f, bool by_default) {
  if (!f.edge_attributes) return by_default;
  return parse_choice<bool>(*f.edge_attributes, "--edge-attributes",
                            {{"spec", true}, {"gl", false}});
}

bool anisotropy_supported() {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    std::string name = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)));
    if (name == "GL_EXT_texture_filter_anisotropic" || name == "GL_ARB_texture_filter_anisotropic")
      return true;
  }
  return false;
}

// SPEC §4: the exact sRGB transfer function of clamp(exposure·L, 0, 1), rounded to 8 bits.
uint8_t encode_srgb(float linear) {
  float c = std::clamp(linear, 0.0f, 1.0f);
  float encoded = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return uint8_t(std::floor(encoded * 255.0f + 0.5f));
}

int run_render(const Flags& f, const std::string& output, const std::string& linear_path) {
  check_output_path(output, {".png"});
  if (!linear_path.empty()) check_output_path(linear_path, {".npy", ".pfm"});
  Scene scene = load_scene(f);
  const RenderOptions& o = scene.options();
  EglContext context;
  bool anisotropic = anisotropy_supported();
  if (o.filter == TextureFilter::kAnisotropic && !anisotropic)
    fmt::print(stderr, "note: this GL has no anisotropic filtering; using trilinear\n");
  GlScene gl(SceneAccess::data(scene), o, anisotropic, clamp_to_triangle(f, true));
  gl.draw();
  std::vector<float> rgba = gl.read_linear();

  // SSAA: the mean of each ssaa×ssaa block in linear space, as facet's resolve computes it.
  const int w = o.width, h = o.height, s = o.ssaa;
  const size_t row = size_t(w) * s;
  std::vector<float> linear(size_t(w) * h * 3);
  std::vector<uint8_t> srgb(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float sum[3] = {0, 0, 0};
      for (int sy = 0; sy < s; ++sy)
        for (int sx = 0; sx < s; ++sx)
          for (int c = 0; c < 3; ++c)
            sum[c] += rgba[((size_t(y) * s + sy) * row + size_t(x) * s + sx) * 4 + c];
      size_t p = size_t(y) * w + x;
      for (int c = 0; c < 3; ++c) {
        linear[p * 3 + c] = sum[c] / float(s * s);
        srgb[p * 4 + c] = encode_srgb(linear[p * 3 + c] * o.exposure);
      }
      srgb[p * 4 + 3] = 255;
    }
  }
  write_png_rgba(output, w, h, srgb.data());
  if (!linear_path.empty()) write_float_file(linear_path, w, h, 3, linear.data());
  return 0;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

// SPEC §9's fair peer: static buffers and resident textures (uploaded before timing), each frame
// timed from glFinish to glFinish, with the resolve and the sRGB encode but no readback.
int run_bench(const Flags& f, int frames, int warmup, bool cache_shadows) {
  if (frames < 1) throw InputError("--frames must be at least 1");
  if (warmup < 0) throw InputError("--warmup must be 0 or more");
  Scene scene = load_scene(f);
  const RenderOptions& o = scene.options();
  EglContext context;
  GlScene gl(SceneAccess::data(scene), o, anisotropy_supported(), clamp_to_triangle(f, false));
  if (cache_shadows) gl.cache_shadows();
  using Clock = std::chrono::steady_clock;
  std::vector<double> times;
  for (int i = 0; i < warmup + frames; ++i) {
    glFinish();
    Clock::time_point start = Clock::now();
    gl.draw();
    gl.encode();
    glFinish();
    double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    if (i >= warmup) times.push_back(ms);
  }
  check_gl("the benchmark frames");
  const char* threads = std::getenv("LP_NUM_THREADS");
  // The features timed, so that a comparison can show both sides drew the same work.
  fmt::print(
      "{{\"frames\":{},\"width\":{},\"height\":{},\"triangles\":{},\"msaa\":{},\"ssaa\":{},"
      "\"filter\":\"{}\",\"shadow_map_faces\":{},\"shadow_map_size\":{},\"lp_num_threads\":{},"
      "\"renderer\":{},\"mesa\":{},\"median_ms\":{:.3f},\"min_ms\":{:.3f}}}\n",
      frames, o.width, o.height, scene.info().triangles, o.msaa, o.ssaa, enum_name(o.filter),
      gl.shadow_face_count(), o.shadows == ShadowMode::kMap ? o.shadow_map_size : 0,
      threads ? json_string(threads) : "null", json_string(context.renderer()),
      json_string(context.mesa_version()), median(times),
      *std::min_element(times.begin(), times.end()));
  return 0;
}

}  // namespace
}  // namespace facet::reference

int main(int argc, char** argv) {
  using namespace facet::reference;
  CLI::App app{"facet_reference: SPEC conventions rendered by OpenGL on Mesa llvmpipe"};
  app.require_subcommand(1);
  Flags render_flags, bench_flags;
  std::string output, linear;
  CLI::App* render = app.add_subcommand("render", "render INPUT to a PNG");
  add_flags(*render, render_flags);
  render->add_option("-o,--output", output, "output PNG")->required();
  render->add_option("--linear", linear, "also write linear RGB before exposure (.npy or .pfm)");
  int frames = 10, warmup = 2;
  CLI::App* bench = app.add_subcommand("bench", "time N frames of INPUT; JSON on stdout");
  add_flags(*bench, bench_flags);
  bench->add_option("--frames", frames, "frames to time")->capture_default_str();
  bench->add_option("--warmup", warmup, "frames rendered before timing")->capture_default_str();
  bool cache_shadows = false;
  bench->add_flag("--cache-shadows", cache_shadows,
                  "draw the shadow maps once, not every frame (as facet bench --cache-shadows)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  try {
    if (render->parsed()) return run_render(render_flags, output, linear);
    return run_bench(bench_flags, frames, warmup, cache_shadows);
  } catch (const facet::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
