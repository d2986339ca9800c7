#include "corridor/core/mode_descriptor.h"

namespace corridor {

// Each registered navigation mode defines its descriptor in src/modes/<name>/descriptor.cc.
#define CORRIDOR_MODE_DECLARE(id, name)         \
  namespace modes::name {                       \
  const NavigationModeDescriptor& descriptor(); \
  }
CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE
#define CORRIDOR_MODE_DECLARE(id, name)       \
  namespace modes::name {                     \
  const GuidanceModeDescriptor& descriptor(); \
  }
CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

namespace {

#define CORRIDOR_MODE_ENTRY(id, name) &modes::name::descriptor,
using DescriptorOf = const NavigationModeDescriptor& (*)();
constexpr std::array<DescriptorOf, kNavigationModeCount> kNavigationDescriptors = {
    CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_ENTRY)};

// Each registered guidance mode defines its descriptor in src/modes/<name>/descriptor.cc.
using GuidanceDescriptorOf = const GuidanceModeDescriptor& (*)();
constexpr std::array<GuidanceDescriptorOf, kGuidanceModeCount> kGuidanceDescriptors = {
    CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_ENTRY)};
#undef CORRIDOR_MODE_ENTRY

}  // namespace

const NavigationModeDescriptor& descriptor(NavigationMode mode) {
  return kNavigationDescriptors[std::size_t(mode)]();
}

const GuidanceModeDescriptor& descriptor(GuidanceMode mode) {
  return kGuidanceDescriptors[std::size_t(mode)]();
}

std::vector<const ModeParameter*> section_parameters(NavigationMode mode,
                                                     ModeParameter::Section section) {
  std::vector<const ModeParameter*> out;
  for (const ModeParameter& p : descriptor(mode).parameters) {
    if (p.section == section) out.push_back(&p);
  }
  return out;
}

ModeParameterValues ModeParameterValues::defaults(ModeParameter::Section section) {
  ModeParameterValues out;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    for (const ModeParameter* p : section_parameters(NavigationMode(m), section)) {
      out.values_[std::size_t(m)].push_back(p->default_value);
    }
  }
  return out;
}

}  // namespace corridor
