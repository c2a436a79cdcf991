#include "robot_bridge/vision/tag_family.h"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>

#include <cassert>
#include <cstdlib>
#include <cstring>

#include "robot_bridge/config/config_error.h"
#include "server/sim/text_values.h"

namespace sam::bridge {
namespace {

struct FamilyFactory {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

constexpr FamilyFactory kFactories[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy},
};

}  // namespace

const std::vector<std::string>& TagFamily::Names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& factory : kFactories) list.emplace_back(factory.name);
    return list;
  }();
  return names;
}

TagFamily::TagFamily(const std::string& name) : name_(name) {
  for (const auto& factory : kFactories) {
    if (name == factory.name) {
      family_ = factory.create();
      destroy_ = factory.destroy;
      return;
    }
  }
  throw ConfigError("unknown tag family '" + sim::ExcerptForMessage(name) + "'" + sim::DidYouMean(name, Names()) +
                    "; allowed: " + sim::JoinNames(Names()));
}

TagFamily::~TagFamily() { destroy_(family_); }

int TagFamily::num_codes() const { return static_cast<int>(family_->ncodes); }
int TagFamily::width_at_border_bits() const { return family_->width_at_border; }
int TagFamily::total_width_bits() const { return family_->total_width; }

cv::Mat TagFamily::TagImage(int id) const {
  assert(id >= 0 && id < num_codes());
  image_u8_t* image = apriltag_to_image(family_, id);
  cv::Mat copy(image->height, image->width, CV_8UC1);
  for (int row = 0; row < image->height; ++row) {
    std::memcpy(copy.ptr(row), image->buf + row * image->stride, image->width);
  }
  // The library does not export image_u8_destroy; the image and its pixels come from calloc.
  std::free(image->buf);
  std::free(image);
  return copy;
}

}  // namespace sam::bridge
