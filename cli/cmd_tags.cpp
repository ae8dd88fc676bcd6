// `fgc tag-sheet`: printable AprilTag markers or a calibration AprilGrid
// (SVG at true size + PNG with its dpi), and the board YAML that
// calibrate-camera reads for the printed grid.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/status.h"
#include "fgc/vision/apriltag_detector.h"
#include "fgc/vision/tag_sheet.h"

namespace fgc::cli {
namespace {
namespace fs = std::filesystem;

struct TagSheetArgs {
  std::string out, png, board_out, family = "tag36h11", ids, grid, page = "a4";
  double size_mm = 20, spacing = 0.3, dpi = 600, margin_mm = 10, gap_mm = 6;
  std::vector<std::string> sizes;
  int start_id = 0;
  bool no_labels = false;
};

// Flags -> page layout options; UsageError for a bad page, family or tag size.
vision::TagSheetOptions SheetOptionsFromArgs(const TagSheetArgs& a) {
  vision::TagSheetOptions o;
  if (a.page == "a4") {
    o.page_width_m = 0.210, o.page_height_m = 0.297;
  } else if (a.page == "a3") {
    o.page_width_m = 0.297, o.page_height_m = 0.420;
  } else if (a.page == "letter") {
    o.page_width_m = 0.2159, o.page_height_m = 0.2794;
  } else {
    const std::vector<double> wh = ParseListFlag("--page", a.page, 2);
    o.page_width_m = wh[0] * 1e-3, o.page_height_m = wh[1] * 1e-3;
  }
  o.margin_m = a.margin_mm * 1e-3;
  o.gap_m = a.gap_mm * 1e-3;
  o.labels = !a.no_labels;
  if (!vision::IsSupportedTagFamily(a.family))
    throw UsageError("--family: unknown tag family '" + a.family + "'");
  if (!(a.size_mm > 0)) throw UsageError("--tag-size-mm: must be positive");
  ThrowIfInvalidOptions(o.Validate(), {{"page_width_m", "--page"},
                                       {"page_height_m", "--page"},
                                       {"margin_m", "--margin-mm"},
                                       {"gap_m", "--gap-mm"},
                                       {"ruler_m", "--page"}});
  return o;
}

// --grid COLSxROWS (+ --tag-size-mm, --spacing, --start-id, --family) -> the AprilGrid.
vision::CalibrationBoard BoardFromArgs(const TagSheetArgs& a) {
  const auto x = a.grid.find('x');
  vision::CalibrationBoard b;
  try {
    if (x == std::string::npos) throw std::invalid_argument(a.grid);
    b.tag_cols = std::stoi(a.grid.substr(0, x));
    b.tag_rows = std::stoi(a.grid.substr(x + 1));
  } catch (const std::exception&) {
    throw UsageError("--grid: expected COLSxROWS, e.g. 6x6, got '" + a.grid + "'");
  }
  b.tag_size_m = a.size_mm * 1e-3;
  b.tag_spacing = a.spacing;
  b.start_id = a.start_id;
  b.family = a.family;
  return b;
}

// --ids at --tag-size-mm, with the --tag-size ID=MM overrides.
std::vector<vision::TagRequest> TagRequestsFromArgs(const TagSheetArgs& a) {
  std::vector<vision::TagRequest> req;
  for (int id : ParseIdsFlag("--ids", a.ids)) req.push_back({id, a.size_mm * 1e-3});
  for (const std::string& s : a.sizes) {  // ID=MM overrides
    const auto eq = s.find('=');
    std::vector<int> id;
    double mm = 0;
    try {
      if (eq == std::string::npos) throw std::invalid_argument(s);
      id = ParseIdsFlag("--tag-size", s.substr(0, eq));
      mm = std::stod(s.substr(eq + 1));
    } catch (const std::exception&) {
      throw UsageError("--tag-size: expected ID=MM, e.g. 10=12, got '" + s + "'");
    }
    if (!(mm > 0)) throw UsageError("--tag-size: size must be positive in '" + s + "'");
    bool found = false;
    for (vision::TagRequest& r : req)
      if (r.id == id.front()) r.size_m = mm * 1e-3, found = true;
    if (!found)
      throw UsageError("--tag-size: tag " + std::to_string(id.front()) + " is not in --ids");
  }
  return req;
}

// The calibration board (--grid) or the markers (--ids) laid out on the page.
vision::TagSheetLayout LayoutFromArgs(const TagSheetArgs& a, const vision::TagSheetOptions& o) {
  if (!a.grid.empty()) {
    if (!a.ids.empty()) throw UsageError("--grid and --ids: give one of them");
    return util::ValueOrThrow(vision::LayoutAprilGrid(BoardFromArgs(a), o));
  }
  if (a.ids.empty()) throw UsageError("give --ids (markers) or --grid (calibration board)");
  if (!a.board_out.empty()) throw UsageError("--board-out: only with --grid");
  return util::ValueOrThrow(vision::LayoutTagSheet(a.family, TagRequestsFromArgs(a), o));
}

// The SVG, the PNG and the board YAML, committed together.
void WriteSheetFiles(const TagSheetArgs& a, const vision::TagSheetLayout& l) {
  if (!fs::path(a.out).parent_path().empty())
    util::ThrowIfError(util::EnsureDirectory(fs::path(a.out).parent_path()));
  Outputs outputs;
  const std::string svg_tmp = outputs.File(a.out);
  const std::string png_tmp = a.png.empty() ? "" : outputs.File(a.png);
  const std::string board_tmp = a.board_out.empty() ? "" : outputs.File(a.board_out);
  outputs.Writing([&] {
    util::ThrowIfError(util::WriteFileAtomic(svg_tmp, vision::TagSheetSvg(l)));
    if (!a.png.empty())
      util::ThrowIfError(vision::WritePngWithDpi(png_tmp, vision::RenderTagSheet(l, a.dpi), a.dpi));
    if (!a.board_out.empty())
      util::ThrowIfError(util::WriteFileAtomic(board_tmp, vision::BoardYaml(l.board)));
  });
  outputs.Commit();
}

int RunTagSheet(const TagSheetArgs& a) {
  const vision::TagSheetOptions o = SheetOptionsFromArgs(a);
  const vision::TagSheetLayout l = LayoutFromArgs(a, o);
  WriteSheetFiles(a, l);
  Info() << "tag-sheet: " << l.items.size() << " tags -> " << a.out << " (print at 100 %)\n";
  if (!a.png.empty()) Info() << "tag-sheet: " << a.png << " (" << a.dpi << " dpi)\n";
  if (!a.board_out.empty())
    Info() << "tag-sheet: board for calibrate-camera -> " << a.board_out << "\n";
  return 0;
}

}  // namespace

void RegisterTagCommands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<TagSheetArgs>();
  CLI::App* sub = app.add_subcommand(
      "tag-sheet",
      "Printable AprilTags: markers for the robot (--ids, sizes per tag) or a camera-calibration "
      "AprilGrid (--grid, + --board-out for calibrate-camera). Writes an SVG in mm (print at "
      "100 % / actual size) and optionally a PNG at --dpi; a ruler on the page checks the print "
      "scale. Tag size = black-square edge. The grid's board YAML uses Kalibr's key names, but the "
      "sheet is not Kalibr's AprilGrid (no 2-bit tag border, no black corner squares, tag 0 at "
      "the top-left): Kalibr cannot use it (docs/vision.md#kalibr-boards).");
  sub->add_option("--out", a->out, "SVG to write")->required();
  sub->add_option("--png", a->png, "Also write this PNG (dpi stored in the file)");
  sub->add_option("--ids", a->ids, "Marker ids, e.g. 0,1,10 or 0-5");
  sub->add_option("--tag-size-mm", a->size_mm, "Black-square edge [mm]")->capture_default_str();
  sub->add_option("--tag-size", a->sizes,
                  "Per-tag size override ID=MM (repeatable), e.g. --tag-size 10=12");
  sub->add_option("--grid", a->grid,
                  "AprilGrid COLSxROWS, e.g. 6x6 (ids from --start-id, row by row)");
  sub->add_option("--spacing", a->spacing,
                  "AprilGrid gap between tags / tag size (Kalibr tagSpacing)")
      ->capture_default_str();
  sub->add_option("--start-id", a->start_id, "AprilGrid first id")->capture_default_str();
  sub->add_option("--board-out", a->board_out,
                  "AprilGrid: board YAML for fgc calibrate-camera --board (Kalibr's keys; "
                  "not a Kalibr target)");
  sub->add_option("--family", a->family, "Tag family")->capture_default_str();
  sub->add_option("--page", a->page, "a4, a3, letter or W,H in mm")->capture_default_str();
  sub->add_option("--margin-mm", a->margin_mm, "Page margin [mm]")->capture_default_str();
  sub->add_option("--gap-mm", a->gap_mm, "Space between markers [mm]")->capture_default_str();
  sub->add_option("--dpi", a->dpi, "PNG resolution [dots per inch]")
      ->check(CLI::Range(50.0, 2400.0))
      ->capture_default_str();
  sub->add_flag("--no-labels", a->no_labels, "No id/size text under the markers");
  sub->callback([&ctx, a] { ctx.run = [a] { return RunTagSheet(*a); }; });
}

}  // namespace fgc::cli
