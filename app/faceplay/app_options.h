// app_options.h — faceplay's command line (CLI11) parsed into AppOptions; main.cpp turns it into a run.
//   faceplay [rig.glb|folder] [rig.hss]          (no rig: the default face, assets/ict-face.glb + .hss, on
//                                                hss-banded, playing its clip from 0 s; --demo-procedural: the
//                                                procedural demo rig)
//   faceplay --headless (--pose p.json | --clip c.csv [--time 1.5]) -o out.png [--size WxH] [--repr NAME]
//            [--bench-frames N] [--heatmap [--heatmap-range auto|MAX] [--mesh-unit U] [--no-legend]] [--wireframe]
//            [--device cpu|cuda|auto] [--camera front|side|three-quarter|AZ,EL,DIST] [--frame-all]
//   faceplay [--recovery-file PATH] ...           (the crash journal, recovery_journal.h)
//   faceplay --script events.json [rig] ...       (windowed, replays timed input events; tests run it under Xvfb)
//   faceplay --review rig.glb A B [--trials N] [--source S] [--seed S] [--reviewer NAME] [--mode M] [--segment SEC]
//            (--out results.csv | --resume results.csv);  faceplay --resume results.csv   (docs/review.md)
//   faceplay [--alpha A] [--beta B] [--mu M] [--influence T]   direct manipulation's weights and t (window)
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace fplay::app {

/// The blind A/B review window's arguments (docs/review.md; review_screen.h's openReviewScreen reads them).
struct ReviewArgs {
  std::string rigPath, a, b;          ///< --review's three values; empty with --resume alone (then from the file)
  std::string out, resume;            ///< exactly one of them
  std::optional<int> trials;          ///< the options below: unset → the file's (--resume) or the default
  std::optional<std::string> source, mode;
  std::optional<std::uint64_t> seed;
  std::optional<double> segmentSeconds;
  std::string reviewer;
};

/// `--repr auto`: the smallest representation meeting the error budget, then the fastest (representation_set.h).
inline constexpr const char* kAutoRepresentation = "auto";

struct AppOptions {
  std::string rigPath;         ///< empty → the procedural demo rig (only with --demo-procedural / --demo-small)
  std::string hssPath;         ///< empty → "<rig stem>.hss" beside the rig when present
  bool headless = false;
  std::string posePath, clipPath, outPath;
  std::optional<double> time;  ///< clip time, seconds; default: the clip's midpoint
  int width = 1280, height = 800;  ///< window size, or the --size of a headless render
  bool sizeGiven = false;
  std::string representation = "dense";  ///< a representation name (core/representation.h) or kAutoRepresentation
  std::string device = "auto";  ///< --device: cpu | cuda | auto (app/faceplay/evaluator_device.h)
  int benchFrames = 0;
  bool heatmap = false, wireframe = false;
  std::string heatmapRange;    ///< --heatmap-range: "" (the fixed default), "auto", or a number in the readout unit
  std::string meshUnit;        ///< --mesh-unit: "" (known rigs, core/mesh_unit.h) or mm / cm / m / none
  bool noLegend = false;       ///< --no-legend: headless heatmap PNGs without the legend
  std::string camera;          ///< --camera: "" (the default view) or a view view_framing.h parses (checked here)
  bool frameAll = false;       ///< --frame-all: frame the clip's frames too, not only the rig's range (view_framing.h)
  std::string recoveryPath;    ///< --recovery-file; "" → RecoveryJournal::defaultPath() (windowed, not scripted)
  std::string scriptPath;
  int demoResolution = 1;      ///< --demo-small: 0 (the ~2k-vertex demo rig, for tests)
  std::optional<ReviewArgs> review;  ///< --review / --resume: the review window instead of the player
  /// Direct manipulation's weights (core/manipulation.h, paper 4.2) and region of influence t (4.3).
  double alpha = 0.3, beta = 0.6, mu = 0.001, influence = 1.0;
  bool defaultRig = false;     ///< no rig and no --demo-*: rigPath = defaultRigPath() (the window plays from 0 s)
};

/// The default face: <source>/assets/ict-face.glb (scripts/make-assets.sh; its blob ict-face.hss beside it).
std::string defaultRigPath();

/// Result of parsing: options, or an exit code (0 for --help, 2 for a usage error) with the text to print.
struct ParsedArgs {
  AppOptions options;
  std::optional<int> exitCode;
  std::string message;
};

/// No rig and no --demo-procedural / --demo-small: the default face (defaultRig), on hss-banded unless --repr says
/// otherwise. Never exits or prints; validation errors (bad --size, --headless without -o, both --pose and --clip) become
/// exitCode 2 with a message naming the option and the value.
ParsedArgs parseAppOptions(int argc, char** argv);

}  // namespace fplay::app
