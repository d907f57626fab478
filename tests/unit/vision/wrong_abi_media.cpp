// A media plugin of another build (tests/unit/vision/test_media.cpp): the right entry point, the
// wrong ABI number. The loader must refuse it.
#include "eyecontact/media/media.hpp"

namespace {
const eyecontact::media::Plugin kOther{eyecontact::media::kAbi + 1};
}

extern "C" __attribute__((visibility("default"))) const eyecontact::media::Plugin*
eyecontact_media_plugin() {
  return &kOther;
}
