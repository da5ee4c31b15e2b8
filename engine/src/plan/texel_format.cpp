#include "plan/texel_format.h"

namespace vkvol::plan {

const char* format_name(TexelFormat format) {
  switch (format) {
    case TexelFormat::R8Unorm: return "R8_UNORM";
    case TexelFormat::R16Unorm: return "R16_UNORM";
    case TexelFormat::R16Float: return "R16_SFLOAT";
    case TexelFormat::R32Float: return "R32_SFLOAT";
    case TexelFormat::Rgba8Unorm: return "R8G8B8A8_UNORM";
    case TexelFormat::Rgba16Float: return "R16G16B16A16_SFLOAT";
    case TexelFormat::Rgba32Float: return "R32G32B32A32_SFLOAT";
    case TexelFormat::S8Uint: return "S8_UINT";
    case TexelFormat::D24UnormS8Uint: return "D24_UNORM_S8_UINT";
    case TexelFormat::D32FloatS8Uint: return "D32_SFLOAT_S8_UINT";
    case TexelFormat::Rgb32Float: return "R32G32B32_SFLOAT";
  }
  return "?";
}

std::uint32_t texel_bytes(TexelFormat format) {
  switch (format) {
    case TexelFormat::R8Unorm:
    case TexelFormat::S8Uint: return 1;
    case TexelFormat::R16Unorm:
    case TexelFormat::R16Float: return 2;
    case TexelFormat::R32Float:
    case TexelFormat::Rgba8Unorm:
    case TexelFormat::D24UnormS8Uint: return 4;
    case TexelFormat::Rgba16Float:
    case TexelFormat::D32FloatS8Uint: return 8;
    case TexelFormat::Rgb32Float: return 12;
    case TexelFormat::Rgba32Float: return 16;
  }
  return 0;
}

TexelFormat volume_format(ElementType type) {
  switch (type) {
    case ElementType::Int8:
    case ElementType::UInt8: return TexelFormat::R8Unorm;
    case ElementType::Int16:
    case ElementType::UInt16: return TexelFormat::R16Unorm;
    case ElementType::Float16: return TexelFormat::R16Float;
    case ElementType::Int32:
    case ElementType::UInt32:
    case ElementType::Float32:
    case ElementType::Float64: return TexelFormat::R32Float;
  }
  return TexelFormat::R32Float;
}

TexelFormat eye_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return TexelFormat::Rgba8Unorm;
    case Precision::Float16: return TexelFormat::Rgba16Float;
    case Precision::Float32: return TexelFormat::Rgba32Float;
    case Precision::Auto: break;  // made concrete before any format is asked (choose_precision)
  }
  return TexelFormat::Rgba16Float;
}

TexelFormat light_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return TexelFormat::R8Unorm;
    case Precision::Float16: return TexelFormat::R16Float;
    case Precision::Float32: return TexelFormat::R32Float;
    case Precision::Auto: break;  // made concrete before any format is asked (choose_precision)
  }
  return TexelFormat::R16Float;
}

TexelFormat translucent_light_format(Precision precision) {
  switch (precision) {
    case Precision::Unorm8: return TexelFormat::Rgba8Unorm;
    case Precision::Float16: return TexelFormat::Rgba16Float;
    case Precision::Float32: return TexelFormat::Rgba32Float;
    case Precision::Auto: break;  // made concrete before any format is asked (choose_precision)
  }
  return TexelFormat::Rgba16Float;
}

}  // namespace vkvol::plan
