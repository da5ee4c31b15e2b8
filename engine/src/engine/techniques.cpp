#include "engine/techniques.h"

namespace vkvol {
namespace {

template <class Technique>
Result<Technique*> lazily(vk::Context& ctx, std::optional<Technique>& slot) {
  if (!slot) {
    VKVOL_ASSIGN(auto created, Technique::create(ctx));
    slot.emplace(std::move(created));
  }
  return &*slot;
}

}  // namespace

Result<void> Techniques::record(vk::Context& ctx, render::Frame& frame, const plan::FramePlan& plan) {
  const auto record_with = [&](auto& slot) -> Result<void> {
    VKVOL_ASSIGN(auto* t, lazily(ctx, slot));
    return t->record(frame, plan);
  };
  switch (plan.technique) {
    case Technique::ViewAligned: return record_with(view_aligned_);
    case Technique::AxisAligned: return record_with(axis_aligned_);
    case Technique::HalfAngle: return record_with(half_angle_);
    case Technique::Translucent: return record_with(translucent_);
  }
  return make_error(ErrorCode::Internal, "the plan names no technique");
}

Result<render::HalfAngle*> Techniques::half_angle(vk::Context& ctx) { return lazily(ctx, half_angle_); }
Result<render::Translucent*> Techniques::translucent(vk::Context& ctx) { return lazily(ctx, translucent_); }

Result<void> Techniques::record_probe(vk::Context& ctx, render::Frame& frame, const plan::FramePlan& plan,
                                      ProbeShader shader) {
  VKVOL_ASSIGN(auto* t, lazily(ctx, view_aligned_));
  return t->record(frame, plan,
                   shader == ProbeShader::Trivial ? render::ViewAligned::Shader::ProbeTrivial
                                                  : render::ViewAligned::Shader::ProbeFetch);
}

}  // namespace vkvol
