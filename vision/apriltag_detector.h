#pragma once
// Thin owner of the AprilTag C library's detector (Debian libapriltag 3.3).
//
// Pixel convention: OpenCV's (centre of pixel (i, j) at x = i, y = j). The C
// library reports coordinates with pixel centres at +0.5 (its corners are
// 0.5 px larger in x and y than OpenCV's); Detect() subtracts that, see
// kAprilTagPixelOffset and the test that measures it on rendered tags.
//
// Corner order (the library's): c0..c3 are the tag corners at tag-frame
// coordinates (-s/2, +s/2), (+s/2, +s/2), (+s/2, -s/2), (-s/2, -s/2), where the
// tag frame has x along the bitmap's columns (to the right when the tag is
// upright), y along its rows (down) and z = x cross y into the tag, origin at
// the centre. So an upright tag seen head-on gives c0 bottom-left,
// c1 bottom-right, c2 top-right, c3 top-left in the image, and
// camera_T_tag = identity rotation. s is the edge of the black square.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include "fgc/util/status.h"

struct apriltag_detector;
struct apriltag_family;

namespace fgc::vision {

// Added to the C library's coordinates to get OpenCV's convention [px].
constexpr double kAprilTagPixelOffset = -0.5;

struct AprilTagDetectorOptions {
  std::string family = "tag36h11";  // tag36h11, tag25h9, tag16h5, tagStandard41h12, ...
  // Detect quads on an image decimated by this factor (>= 1): ~4x faster at 2;
  // corners are still refined on the full image (refine_edges, subpixel_refine),
  // so accuracy is kept for tags >= ~30 px. Default 2 (the library's default).
  double quad_decimate = 2.0;
  // Gaussian blur sigma [px] before quad detection (0 = none; negative sharpens).
  double quad_sigma = 0.0;
  int threads = 1;           // worker threads of the C library
  bool refine_edges = true;  // snap quad edges to strong gradients (library option)
  double decode_sharpening = 0.25;
  int max_bits_corrected = 2;  // bit errors accepted when decoding (library default 2)
  double min_margin = 10.0;    // drop detections with decision margin below this
  // Extra sub-pixel refinement of each edge by least-squares fitting of the
  // edge's grey-level profile (ours, see SubpixelRefine in the .cpp); improves
  // corners from ~0.1 px to a few hundredths on clean images.
  bool subpixel_refine = true;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

struct TagDetection {
  int id = -1;
  std::array<cv::Point2d, 4> corners_px;  // c0..c3, library order (see top), OpenCV pixels
  cv::Point2d centre_px;                  // projective centre: intersection of the diagonals
  double margin = 0;                      // decision margin of the decoding
  int hamming = 0;                        // bits corrected
};

// Names accepted for AprilTagDetectorOptions::family.
std::vector<std::string> SupportedTagFamilies();
bool IsSupportedTagFamily(const std::string& name);

// Intersection of the diagonals c0-c2 and c1-c3.
cv::Point2d DiagonalIntersection(const std::array<cv::Point2d, 4>& c);

// Detectors of the same family and max_bits_corrected share the family's decoding table: the
// first one in a process builds it (tag36h11 with 2 bits: 36 MB, 60-80 ms), later ones take
// ~1 us; it stays until the process exits. Detectors may be used on several threads at once
// (their Detect calls take turns while the C library's stderr is redirected, see the .cpp).
class AprilTagDetector {
 public:
  // FGC_CHECKs that the family is supported (validate user input with
  // IsSupportedTagFamily first).
  explicit AprilTagDetector(const AprilTagDetectorOptions& options = {});
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;

  // Detects tags in an 8-bit grey image, optionally only inside roi (results
  // are in full-image coordinates). No copy of the pixels is made.
  std::vector<TagDetection> Detect(const cv::Mat& grey, const cv::Rect& roi = cv::Rect()) const;
  // The same for several regions in one call: each region's detections (sorted by id) in the
  // order of the regions, a tag seen by two overlapping regions twice. Cheaper than a call per
  // region (the C library's stderr is redirected once).
  std::vector<TagDetection> Detect(const cv::Mat& grey, const std::vector<cv::Rect>& rois) const;

  const AprilTagDetectorOptions& options() const { return options_; }
  // The family's bitmap (family total width square, 0 black / 255 white,
  // including the white border ring), from the C library.
  cv::Mat TagBitmap(int id) const;
  // Black-square edge in bitmap cells (8 for tag36h11) and bitmap width (10).
  int black_width_cells() const;
  int total_width_cells() const;
  int family_size() const;

 private:
  void DetectInside(const cv::Mat& grey, const cv::Rect& roi, std::vector<TagDetection>* all) const;

  AprilTagDetectorOptions options_;
  apriltag_family* family_ = nullptr;
  apriltag_detector* td_ = nullptr;
};

// Bitmap of tag `id` of `family` as above (for the renderer); FGC_CHECKs the id.
cv::Mat AprilTagBitmap(const std::string& family, int id, int* black_width_cells = nullptr);
// Number of codes (ids 0..n-1) of a family.
int TagFamilySize(const std::string& family);

}  // namespace fgc::vision
