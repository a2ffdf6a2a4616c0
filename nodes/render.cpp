// Render: a ray-cast preview picture of the cave (issue 6), as an Image value holding a PNG.
#include "graph/registry.hpp"
#include "nodes/kernels/png.hpp"
#include "nodes/kernels/render.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::nodes {
namespace {

// ---- Declaration -------------------------------------------------------------------------
graph::NodeDecl declaration() {
  graph::NodeDecl d;
  d.type_id = "Render";
  d.category = "Output";
  d.doc = "Ray-casts a preview picture of the cave lit by a flashlight at the camera, with "
          "ambient occlusion, from inside the passage, along it, or from outside";
  d.version = 1;
  d.inputs = {
      {"mesh", kMeshType, true, false, "The cave mesh"},
      {"instances", kInstancesType, false, true, "Placed assets (rocks, stalactites), drawn with their own meshes"},
      {"curve", kCurveType, false, false, "The spline's samples; the inside and along cameras follow it"},
  };
  d.outputs = {{"image", kImageType, true, false, "The picture, encoded as a .png file"}};
  d.params = {
      graph::int_param("width", 640, 16, 8192, "px", "Picture width").with_soft_range(64, 2048),
      graph::int_param("height", 360, 16, 8192, "px", "Picture height").with_soft_range(64, 2048),
      graph::enum_param("camera", "inside", {"inside", "along", "outside"},
                        "inside: near the start looking down the passage; along: at t along the "
                        "curve; outside: the whole cave from above one side"),
      graph::float_param("t", 0, 0, 1, "",
                         "Along camera: fraction of the curve's length (0 start, 1 end)"),
      graph::float_param("fov_deg", 70, 10, 150, "deg", "Vertical field of view"),
      graph::float_param(
          "look_ahead", 400, 1, 1e6, "cm",
          "Along the curve: how far ahead and behind the camera aims, to follow bends")
          .with_soft_range(50, 2000),
      graph::float_param(
          "light_range", 350, 1, 1e7, "cm",
          "Distance at which the flashlight has dimmed to half; raise it for big caves")
          .with_soft_range(50, 5000),
      graph::int_param("ao_samples", 6, 0, 64, "",
                       "Ambient-occlusion rays per pixel (0 turns it off)")
          .with_soft_range(0, 16),
      graph::float_param("ao_radius", 150, 1, 1e6, "cm",
                         "Geometry closer than this darkens crevices")
          .with_soft_range(10, 1000),
  };
  return d;
}

kernels::CameraMode camera_mode(const std::string& name) {
  if (name == "outside") return kernels::CameraMode::kOutside;
  if (name == "along") return kernels::CameraMode::kAlong;
  return kernels::CameraMode::kInside;
}

// ---- Execute -----------------------------------------------------------------------------
void execute(graph::ExecContext& ctx) {
  const graph::ParamSet& ps = ctx.params();
  const auto* mesh = input_as<kernels::Mesh>(ctx, "mesh");
  const auto* curve = input_as<kernels::Curve>(ctx, "curve");

  kernels::CameraParams cp;
  cp.mode = camera_mode(ps.get_string("camera"));
  cp.t = ps.get_float("t");
  cp.fov_deg = ps.get_float("fov_deg");
  cp.aspect = static_cast<double>(ps.get_int("width")) / static_cast<double>(ps.get_int("height"));
  cp.look_ahead = ps.get_float("look_ahead");
  cp.light_range = ps.get_float("light_range");
  auto camera = kernels::place_camera(*mesh, curve, cp);
  if (!camera.ok()) {
    kernels::KernelError e = camera.error();
    if (e.field == "curve" && !curve) {
      e.field = "camera";  // the user picked a camera that needs a curve: name the param
      e.message = "the " + ps.get_string("camera") + " camera needs the spline's curve connected; "
                  "connect a Spline to curve or use camera outside";
    }
    return fail_from_kernel(ctx, e);
  }

  kernels::RenderScene scene;
  scene.mesh = mesh;
  for (const auto& v : ctx.inputs("instances")) scene.instances.push_back(input_as<kernels::Instances>(v));
  kernels::RenderParams rp;
  rp.width = static_cast<int>(ps.get_int("width"));
  rp.height = static_cast<int>(ps.get_int("height"));
  rp.camera = camera.value();
  rp.ao_samples = static_cast<int>(ps.get_int("ao_samples"));
  rp.ao_radius = ps.get_float("ao_radius");
  rp.on_progress = [&ctx](double f) { ctx.report_progress(f); };
  rp.is_cancelled = [&ctx] { return ctx.is_cancelled(); };
  auto rendered = kernels::render_image(scene, rp);
  if (!rendered.ok()) return fail_from_kernel(ctx, rendered.error());

  kernels::Image image = std::move(rendered).value().image;
  auto png = kernels::encode_png(image);
  if (!png.ok()) return fail_from_kernel(ctx, png.error());
  image.png = std::move(png).value();
  output_as(ctx, "image", std::move(image));
}

}  // namespace

// ---- Registration ------------------------------------------------------------------------
void register_render(graph::Registry& registry) {
  graph::NodeDecl d = declaration();
  d.execute = execute;
  registry.add_node(std::move(d));
}

}  // namespace grotto::nodes
