#pragma once
namespace vkvol {
const char* version_string();
}
