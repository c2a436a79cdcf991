// An AprilTag family of the apriltag library, chosen by name ("tag36h11"), and its tag images.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

struct apriltag_family;

namespace sam::bridge {

class TagFamily {
 public:
  // Throws ConfigError for an unknown name, listing the known ones.
  explicit TagFamily(const std::string& name);
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  static const std::vector<std::string>& Names();

  const std::string& name() const { return name_; }
  int num_codes() const;
  // Width in bits of the black-bordered square whose outer corners the detector reports.
  int width_at_border_bits() const;
  // Width in bits of the whole pattern, white border included.
  int total_width_bits() const;
  apriltag_family* get() const { return family_; }

  // The tag's pattern as apriltag_to_image makes it: CV_8UC1, total_width_bits() square, one pixel
  // per bit, white border included, row 0 at the top of the printed tag. Asserts a valid id.
  cv::Mat TagImage(int id) const;

 private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

}  // namespace sam::bridge
