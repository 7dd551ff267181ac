// A soak test of the command line (docs/HARDENING.md): a few hundred randomly
// corrupted copies of the shipped files (the paper's scenarios and
// observations, the example camera, the test meshes, and a small rendered
// clip), each given to the subcommand that reads it. Every run must end with
// exit code 0, 1 or 2 (never a signal or a hang), print a message on stderr
// when it fails, and leave no output file and no temporary file behind when
// it fails (only the requested outputs when it succeeds).
//
// The corruptions are reproducible (fixed seed): truncation, wrong types, huge
// numbers (1e308 and the unrepresentable 1e400), NaN and Infinity tokens,
// negative and zero values, wrong units (degrees for radians, millimetres for
// metres), deleted keys, duplicated keys, unknown keys, random bytes. A failing
// input is kept in BUILD/soak_failures/ for tests/data/fuzz_regressions/.
//
// AEROFIT_SOAK_RUNS=N runs every k-th case only (at least N runs; the ASan
// build of CI uses it), so that every kind of file is still covered. A
// program built without the vision component has no render and track: their
// cases are left out.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"
#include "tools/cli_util.h"

namespace aerofit::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::uint64_t kSeed = 20240611;
// No run of these small inputs takes more than a few seconds; a run that does
// is a hang.
constexpr int kRunTimeoutSeconds = 60;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A reproducible generator (mt19937_64 is specified exactly by the standard;
// the distributions are not, so they are not used).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  std::size_t Below(std::size_t n) { return n == 0 ? 0 : engine_() % n; }
  bool OneIn(std::size_t n) { return Below(n) == 0; }
  std::uint8_t Byte() { return static_cast<std::uint8_t>(engine_()); }

 private:
  std::mt19937_64 engine_;
};

// ------------------------------------------------------------ corruptions

enum class Corruption {
  kTruncate,
  kWrongType,
  kHugeNumber,
  kNanToken,
  kNegativeOrZero,
  kWrongUnits,
  kDeleteKey,
  kDuplicateKey,
  kUnknownKey,
  kRandomBytes,
};
constexpr int kCorruptionKinds = 10;

const char* Name(Corruption c) {
  switch (c) {
    case Corruption::kTruncate:
      return "truncate";
    case Corruption::kWrongType:
      return "wrong type";
    case Corruption::kHugeNumber:
      return "huge number";
    case Corruption::kNanToken:
      return "NaN/Infinity";
    case Corruption::kNegativeOrZero:
      return "negative/zero";
    case Corruption::kWrongUnits:
      return "wrong units";
    case Corruption::kDeleteKey:
      return "deleted key";
    case Corruption::kDuplicateKey:
      return "duplicated key";
    case Corruption::kUnknownKey:
      return "unknown key";
    case Corruption::kRandomBytes:
      return "random bytes";
  }
  return "?";
}

std::string Truncate(const std::string& text, Rng& rng, std::string* what) {
  const std::size_t n = rng.Below(text.size());
  *what = "truncated to " + std::to_string(n) + " of " + std::to_string(text.size()) + " bytes";
  return text.substr(0, n);
}

std::string RandomBytes(const std::string& text, Rng& rng, std::string* what) {
  std::string out = text;
  const std::size_t n = 1 + rng.Below(8);
  std::ostringstream w;
  w << n << " random bytes at";
  for (std::size_t k = 0; k < n && !out.empty(); ++k) {
    const std::size_t at = rng.Below(out.size());
    const char b = static_cast<char>(rng.Byte());
    if (rng.OneIn(3)) {
      out.insert(out.begin() + static_cast<std::ptrdiff_t>(at), b);
    } else {
      out[at] = b;
    }
    w << " " << at;
  }
  *what = w.str();
  return out;
}

// Every node of a JSON document, with its pointer.
void Walk(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>* all) {
  all->push_back(at);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) Walk(it.value(), at / it.key(), all);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) Walk(j[i], at / i, all);
  }
}

template <typename Pred>
std::vector<json::json_pointer> Nodes(const json& doc, Pred pred) {
  std::vector<json::json_pointer> all, out;
  Walk(doc, json::json_pointer(), &all);
  for (const auto& p : all) {
    if (pred(doc.at(p))) out.push_back(p);
  }
  return out;
}

// A placeholder string that the dump replaces by a raw token (1e400, NaN),
// which JSON values cannot hold.
constexpr char kRaw[] = "@@raw@@";

std::string DumpWithRaw(const json& doc, const std::string& raw) {
  std::string text = doc.dump(1);
  const std::string quoted = std::string("\"") + kRaw + "\"";
  for (std::size_t at = text.find(quoted); at != std::string::npos; at = text.find(quoted, at)) {
    text.replace(at, quoted.size(), raw);
    at += raw.size();
  }
  return text;
}

// One corruption of a JSON file; `what` describes it.
std::string CorruptJson(const std::string& text, Corruption kind, Rng& rng, std::string* what) {
  if (kind == Corruption::kTruncate) return Truncate(text, rng, what);
  if (kind == Corruption::kRandomBytes) return RandomBytes(text, rng, what);
  json doc = json::parse(text);
  auto numbers = Nodes(doc, [](const json& v) { return v.is_number(); });
  auto objects = Nodes(doc, [](const json& v) { return v.is_object() && !v.empty(); });
  auto any = Nodes(doc, [](const json&) { return true; });
  any.erase(any.begin());  // not the root
  auto pick = [&](const std::vector<json::json_pointer>& from) {
    return from[rng.Below(from.size())];
  };
  std::string raw;
  switch (kind) {
    case Corruption::kWrongType: {
      const auto p = pick(any);
      static const json kValues[] = {"text",
                                     true,
                                     nullptr,
                                     json::array(),
                                     json::object(),
                                     json::array({1, 2}),
                                     3,
                                     json::array({"a"})};
      const json& v = kValues[rng.Below(std::size(kValues))];
      *what = p.to_string() + " := " + v.dump();
      doc[p] = v;
      break;
    }
    case Corruption::kHugeNumber: {
      const auto p = pick(numbers);
      static const char* kTokens[] = {
          "1e308", "-1e308", "1e400", "-1e400", "1.8e308", "4294967296", "9223372036854775808",
          "5e-324"};
      raw = kTokens[rng.Below(std::size(kTokens))];
      *what = p.to_string() + " := " + raw;
      doc[p] = kRaw;
      break;
    }
    case Corruption::kNanToken: {
      const auto p = pick(numbers);
      static const char* kTokens[] = {"NaN", "nan", "Infinity", "-Infinity", "inf", "\"NaN\""};
      raw = kTokens[rng.Below(std::size(kTokens))];
      *what = p.to_string() + " := " + raw;
      doc[p] = kRaw;
      break;
    }
    case Corruption::kNegativeOrZero: {
      const auto p = pick(numbers);
      const double x = doc[p].get<double>();
      const double values[] = {-x, 0.0, -1.0, -0.0, x == 0 ? -1e-9 : -std::abs(x)};
      const double v = values[rng.Below(std::size(values))];
      *what = p.to_string() + " := " + json(v).dump();
      doc[p] = v;
      break;
    }
    case Corruption::kWrongUnits: {
      const auto p = pick(numbers);
      // Degrees for radians and back, millimetres for metres, rev/s for rad/s.
      const double factors[] = {180.0 / std::numbers::pi,
                                std::numbers::pi / 180.0,
                                1000.0,
                                0.001,
                                2.0 * std::numbers::pi,
                                100.0};
      const double f = factors[rng.Below(std::size(factors))];
      *what = p.to_string() + " *= " + json(f).dump();
      doc[p] = doc[p].get<double>() * f;
      break;
    }
    case Corruption::kDeleteKey: {
      const auto p = pick(objects);
      json& o = doc[p];
      auto it = o.begin();
      std::advance(it, static_cast<std::ptrdiff_t>(rng.Below(o.size())));
      *what = "deleted " + (p / it.key()).to_string();
      o.erase(it);
      break;
    }
    case Corruption::kDuplicateKey: {
      // The same key twice in one object, the copy with another value (the
      // text keeps both; which one a parser keeps is its choice).
      const auto p = pick(objects);
      json& o = doc[p];
      auto it = o.begin();
      std::advance(it, static_cast<std::ptrdiff_t>(rng.Below(o.size())));
      const std::string key = it.key();
      static const char* kValues[] = {"0", "-1", "\"x\"", "[]", "{}", "1e308", "true"};
      raw = std::string("\"") + key + "\": " + kValues[rng.Below(std::size(kValues))];
      *what = "duplicated " + (p / key).to_string() + " as " + raw;
      o[kRaw] = 0;  // becomes `raw` in the dump: "@@raw@@": 0 -> key: value
      std::string out = doc.dump(1);
      const std::string marker = std::string("\"") + kRaw + "\": 0";
      out.replace(out.find(marker), marker.size(), raw);
      return out;
    }
    case Corruption::kUnknownKey: {
      const auto p = pick(objects);
      doc[p]["extra_key"] = 1;
      *what = "added " + (p / "extra_key").to_string();
      break;
    }
    default:
      break;
  }
  return DumpWithRaw(doc, raw);
}

// One corruption of a text mesh file (OBJ, ASCII STL).
std::string CorruptMesh(const std::string& text, Corruption kind, Rng& rng, std::string* what) {
  if (kind == Corruption::kTruncate) return Truncate(text, rng, what);
  if (kind == Corruption::kRandomBytes) return RandomBytes(text, rng, what);
  std::vector<std::string> lines;
  {
    std::stringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  auto join = [&] {
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
  };
  if (kind == Corruption::kDeleteKey || kind == Corruption::kDuplicateKey) {
    const std::size_t i = rng.Below(lines.size());
    *what = std::string(kind == Corruption::kDeleteKey ? "deleted" : "duplicated") + " line " +
            std::to_string(i + 1);
    if (kind == Corruption::kDeleteKey) {
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
    }
    return join();
  }
  if (kind == Corruption::kUnknownKey) {
    const std::size_t i = rng.Below(lines.size() + 1);
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), "bogus 1 2 3");
    *what = "unknown statement at line " + std::to_string(i + 1);
    return join();
  }
  // Replace one number token (a coordinate or a face index).
  static const std::regex number(R"((^|[\s/])(-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?)(?=$|[\s/]))");
  std::vector<std::pair<std::size_t, std::size_t>> spans;  // offset, length
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number);
       it != std::sregex_iterator(); ++it) {
    spans.emplace_back(static_cast<std::size_t>(it->position(2)),
                       static_cast<std::size_t>(it->length(2)));
  }
  if (spans.empty()) return Truncate(text, rng, what);
  const auto [at, len] = spans[rng.Below(spans.size())];
  const std::string old = text.substr(at, len);
  std::string token;
  switch (kind) {
    case Corruption::kWrongType: {
      static const char* k[] = {"x", "1,5", "0x10", "--1", "1..2", ""};
      token = k[rng.Below(std::size(k))];
      break;
    }
    case Corruption::kHugeNumber: {
      static const char* k[] = {"1e308", "-1e308", "1e400", "2147483648", "99999999999999999999"};
      token = k[rng.Below(std::size(k))];
      break;
    }
    case Corruption::kNanToken: {
      static const char* k[] = {"nan", "NaN", "inf", "-inf", "Infinity"};
      token = k[rng.Below(std::size(k))];
      break;
    }
    case Corruption::kNegativeOrZero: {
      static const char* k[] = {"0", "-1", "-0", "-2147483648"};
      token = k[rng.Below(std::size(k))];
      break;
    }
    case Corruption::kWrongUnits: {
      std::ostringstream s;
      s.precision(17);
      s << std::strtod(old.c_str(), nullptr) * (rng.OneIn(2) ? 1000.0 : 1e-6);
      token = s.str();
      break;
    }
    default:
      break;
  }
  *what = "byte " + std::to_string(at) + ": '" + old + "' := '" + token + "'";
  return text.substr(0, at) + token + text.substr(at + len);
}

// ---------------------------------------------------------------- runs

struct RunOutcome {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  bool timed_out = false;
  std::string stderr_text;
  double seconds = 0.0;
};

// Runs `aerofit ARGS` in `dir` with stdout and stderr apart, under a time
// limit. `exec` replaces the shell, so a signal reaches the wait status.
RunOutcome RunIn(const std::string& dir, const std::string& args) {
  const std::string err = dir + "/../stderr.txt";
  const std::string cmd = "cd '" + dir + "' && exec timeout -s KILL " +
                          std::to_string(kRunTimeoutSeconds) + " '" + AEROFIT_EXE + "' " + args +
                          " > /dev/null 2> '" + err + "' < /dev/null";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  RunOutcome r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  } else if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    // timeout(1) reports a killed child as 128 + 9 (and 124 for TERM).
    if (r.exit_code == 137 || r.exit_code == 124) r.timed_out = true;
    if (r.exit_code > 128 && !r.timed_out) r.signal = r.exit_code - 128;
  }
  r.stderr_text = ReadBytes(err);
  fs::remove(err);
  return r;
}

std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// One soak case: a corrupted input in its own directory and the command
// that reads it, with the outputs it asks for (in out/).
struct Case {
  std::string label;       // "F1.json #3"
  std::string subcommand;  // for the summary
  std::string corruption;  // what was done
  // Writes the case's files into `dir` and returns the arguments.
  std::function<std::string(const std::string& dir)> setup;
  std::vector<std::string> outputs;  // files the command writes into out/
  std::string input_name;            // the corrupted file, kept on failure
  std::string input_bytes;
};

class SoakCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(TempDir("soak"));
    // Cheap copies of the paper's scenarios for the observation files (which
    // name ../R2.json etc.): the same flights at low mesh resolution, so
    // that a fit that goes ahead is quick.
    fs::create_directories(*root_ + "/lowres");
    for (const char* id : {"F1", "F2", "R1", "R2", "S1", "T1", "T2"}) {
      json s = json::parse(ReadBytes(PaperDir() + "/" + id + ".json"));
      json& b = s["body"];
      for (const auto& [k, v] :
           {std::pair{"rings", 3}, {"sectors", 8}, {"n_lat", 6}, {"n_lon", 8}}) {
        if (b.contains(k)) b[k] = v;
      }
      WriteBytes(*root_ + "/lowres/" + id + ".json", s.dump(1));
    }
    if (!AEROFIT_WITH_VISION) return;
    // A small clip for `track`: the low-resolution T2 through a 320x180
    // version of the example camera.
    json cam = json::parse(ReadBytes(SourceDir() + "/vision/examples/side_camera.json"));
    cam["image_size"] = {320, 180};
    cam["K"] = {{250, 0, 159.5}, {0, 250, 89.5}, {0, 0, 1}};
    WriteBytes(*root_ + "/small_camera.json", cam.dump(1));
    const RunResult r = RunAerofit(
        "render lowres/T2.json --camera small_camera.json --out clip.avi "
        "--fps 12 --exposure 0 --noise 1",
        *root_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static std::string* root_;
};
std::string* SoakCli::root_ = nullptr;

std::vector<Case> MakeCases(const std::string& root) {
  Rng rng(kSeed);
  std::vector<Case> cases;
  auto corruption_of = [](int k) { return static_cast<Corruption>(k % kCorruptionKinds); };
  auto add_json = [&](const std::string& label, const std::string& text, int n,
                      const std::function<void(Case*, const std::string& bytes, int k)>& make) {
    for (int k = 0; k < n; ++k) {
      Case c;
      c.label = label + " #" + std::to_string(k);
      const Corruption kind = corruption_of(k);
      std::string what;
      const std::string bytes = CorruptJson(text, kind, rng, &what);
      c.corruption = std::string(Name(kind)) + ": " + what;
      make(&c, bytes, k);
      cases.push_back(std::move(c));
    }
  };

  // Scenarios: aerofit simulate, with a CSV and now and then a plot. R1 (the
  // screw kick) is the slowest flight: fewer variants.
  for (const char* id : {"F1", "F2", "R1", "R2", "S1", "T1", "T2"}) {
    const std::string name = std::string(id) + ".json";
    const int n = std::string(id) == "R1" ? 10 : 24;
    add_json(
        name, ReadBytes(PaperDir() + "/" + name), n, [&](Case* c, const std::string& bytes, int k) {
          c->subcommand = "simulate";
          c->input_name = name;
          c->input_bytes = bytes;
          c->outputs = {"flight.json", "flight.csv"};
          std::string args = "simulate " + name + " --out out/flight.json --csv out/flight.csv";
          if (k % 6 == 5) {
            c->outputs.push_back("flight.png");
            args += " --plot out/flight.png";
          }
          c->setup = [name, bytes, args](const std::string& dir) {
            WriteBytes(dir + "/" + name, bytes);
            return args;
          };
        });
  }

  // Observations: aerofit fit of cd alone (the answer does not matter, only
  // that the program ends well), the balls to convergence, the frisbee for
  // one solver iteration per active-set pass (its full fit takes a minute,
  // under ASan ten); the scenarios they name are the low-resolution copies
  // one directory up.
  for (const char* id : {"balls", "frisbee"}) {
    const std::string name = std::string(id) + ".json";
    add_json(name, ReadBytes(PaperDir() + "/observations/" + name), 15,
             [&](Case* c, const std::string& bytes, int) {
               c->subcommand = "fit";
               c->input_name = "obs/" + name;
               c->input_bytes = bytes;
               c->outputs = {"fit.json"};
               const std::string iterations = std::string(id) == "balls" ? "10" : "1";
               c->setup = [root, name, bytes, iterations](const std::string& dir) {
                 fs::create_directories(dir + "/obs");
                 for (const auto& e : fs::directory_iterator(root + "/lowres")) {
                   fs::copy_file(e.path(), dir + "/" + e.path().filename().string());
                 }
                 WriteBytes(dir + "/obs/" + name, bytes);
                 return "fit obs/" + name + " --free cd --max-iterations " + iterations +
                        " --out out/fit.json";
               };
             });
  }

  // The example camera: aerofit render of a short, cheap flight at a low
  // frame rate, with its truth file.
  if (AEROFIT_WITH_VISION) {
    add_json(
        "side_camera.json", ReadBytes(SourceDir() + "/vision/examples/side_camera.json"), 40,
        [&](Case* c, const std::string& bytes, int) {
          c->subcommand = "render";
          c->input_name = "camera.json";
          c->input_bytes = bytes;
          c->outputs = {"clip.avi", "truth.json"};
          c->setup = [root, bytes](const std::string& dir) {
            fs::copy_file(root + "/lowres/T2.json", dir + "/T2.json");
            WriteBytes(dir + "/camera.json", bytes);
            return std::string(
                "render T2.json --camera camera.json --out out/clip.avi --truth out/truth.json "
                "--fps 4 --exposure 0 --noise 0");
          };
        });
  }

  // Meshes: a mesh body by path, simulated.
  for (const char* mesh : {"cube_quads.obj", "tetrahedron.stl"}) {
    const std::string text = ReadBytes(std::string(AEROFIT_TEST_DATA_DIR) + "/meshes/" + mesh);
    const std::string ext = fs::path(mesh).extension().string();
    for (int k = 0; k < 32; ++k) {
      Case c;
      c.label = std::string(mesh) + " #" + std::to_string(k);
      c.subcommand = "simulate";
      const Corruption kind = corruption_of(k);
      std::string what;
      const std::string bytes = CorruptMesh(text, kind, rng, &what);
      c.corruption = std::string(Name(kind)) + ": " + what;
      c.input_name = "shape" + ext;
      c.input_bytes = bytes;
      c.outputs = {"flight.json"};
      const std::string scenario =
          json({{"format", "aerofit.scenario/1"},
                {"body",
                 {{"kind", "mesh"}, {"path", "shape" + ext}, {"scale", 0.1}, {"mass", 0.05}}},
                {"coefficients", {{"cd", 0.2}}},
                {"launch", {{"speed", 8}, {"pitch_deg", 30}, {"height", 1}, {"spin", {0, 20, 0}}}},
                {"samples", {{"rate_hz", 20}}}})
              .dump(1);
      c.setup = [bytes, ext, scenario](const std::string& dir) {
        WriteBytes(dir + "/shape" + ext, bytes);
        WriteBytes(dir + "/mesh.json", scenario);
        return std::string("simulate mesh.json --out out/flight.json");
      };
      cases.push_back(std::move(c));
    }
  }

  // A video: aerofit track on truncated or overwritten copies of a small
  // MJPEG clip (the decoder is OpenCV's; the program must still end well).
  if (AEROFIT_WITH_VISION) {
    const std::string clip = ReadBytes(root + "/clip.avi");
    for (int k = 0; k < 16; ++k) {
      Case c;
      c.label = "clip.avi #" + std::to_string(k);
      c.subcommand = "track";
      std::string what;
      const std::string bytes =
          k % 2 == 0 ? Truncate(clip, rng, &what) : RandomBytes(clip, rng, &what);
      c.corruption = std::string(k % 2 == 0 ? "truncate" : "random bytes") + ": " + what;
      c.input_name = "clip.avi";
      c.input_bytes = bytes;
      c.outputs = {"track.json"};
      std::string args = "track clip.avi --out out/track.json";
      if (k % 3 == 0) {
        c.outputs.push_back("montage.png");
        args += " --overlay out/montage.png";
      }
      c.setup = [bytes, args](const std::string& dir) {
        WriteBytes(dir + "/clip.avi", bytes);
        return args;
      };
      cases.push_back(std::move(c));
    }
  }
  // A design: aerofit plan with a target and a two-point sweep, now and
  // then a plot (last, so that the cases before keep their corruptions).
  add_json("ball_side.json", ReadBytes(SourceDir() + "/datasets/plan/ball_side.json"), 24,
           [&](Case* c, const std::string& bytes, int k) {
             c->subcommand = "plan";
             c->input_name = "design.json";
             c->input_bytes = bytes;
             c->outputs = {"plan.json"};
             std::string args =
                 "plan design.json --target cd=1% --sweep fps=20,40 --out out/plan.json";
             if (k % 4 == 3) {
               c->outputs.push_back("plan.png");
               args += " --plot out/plan.png";
             }
             c->setup = [bytes, args](const std::string& dir) {
               fs::copy_file(SourceDir() + "/datasets/plan/ball.json", dir + "/ball.json");
               WriteBytes(dir + "/design.json", bytes);
               return args;
             };
           });
  return cases;
}

TEST_F(SoakCli, CorruptedFilesEndWellAndLeaveNoPartialOutput) {
  const std::vector<Case> all = MakeCases(*root_);
  std::size_t stride = 1;
  if (const char* env = std::getenv("AEROFIT_SOAK_RUNS")) {
    const long want = std::atol(env);
    if (want > 0 && static_cast<std::size_t>(want) < all.size()) stride = all.size() / want;
  }
  const std::string failures_dir = std::string(AEROFIT_BINARY_DIR) + "/soak_failures";
  std::map<std::string, std::map<int, int>> exits;  // subcommand -> exit code -> count
  int runs = 0;
  double slowest = 0.0;
  std::string slowest_label;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < all.size(); i += stride) {
    const Case& c = all[i];
    const std::string dir = *root_ + "/case";
    fs::remove_all(dir);
    fs::create_directories(dir + "/out");
    const std::string args = c.setup(dir);
    const RunOutcome r = RunIn(dir, args);
    ++runs;
    ++exits[c.subcommand][r.signal ? -r.signal : r.exit_code];
    if (r.seconds > slowest) {
      slowest = r.seconds;
      slowest_label = c.label;
    }

    std::vector<std::string> problems;
    if (r.timed_out) {
      problems.push_back("did not end within " + std::to_string(kRunTimeoutSeconds) + " s");
    } else if (r.signal) {
      problems.push_back("killed by signal " + std::to_string(r.signal));
    } else if (r.exit_code < 0 || r.exit_code > 2) {
      problems.push_back("exit code " + std::to_string(r.exit_code) + " (expected 0, 1 or 2)");
    }
    // Sanitizer reports go to stderr; a clean run has none.
    for (const char* report :
         {"ERROR: AddressSanitizer", "runtime error:", "ERROR: LeakSanitizer"}) {
      if (r.stderr_text.find(report) != std::string::npos) {
        problems.push_back(std::string("sanitizer report (") + report + ")");
      }
    }
    const std::vector<std::string> left = FilesIn(dir + "/out");
    if (r.exit_code != 0) {
      if (r.stderr_text.find_first_not_of(" \n") == std::string::npos) {
        problems.push_back("failed without a message on stderr");
      }
      if (!left.empty()) problems.push_back("left files behind: " + left.front() + " ...");
    } else {
      std::vector<std::string> want = c.outputs;
      std::sort(want.begin(), want.end());
      if (left != want) {
        std::string got;
        for (const std::string& f : left) got += " " + f;
        problems.push_back("succeeded but wrote [" + got + " ] instead of the requested outputs");
      }
    }
    // Temporary files anywhere in the case directory.
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (e.path().filename().string().find(".tmp-") != std::string::npos) {
        problems.push_back("temporary file left: " + e.path().filename().string());
      }
    }
    if (!problems.empty()) {
      std::string all_problems;
      for (const std::string& p : problems) all_problems += "\n  - " + p;
      const std::string keep =
          failures_dir + "/" + std::to_string(i) + "_" + fs::path(c.input_name).filename().string();
      fs::create_directories(failures_dir);
      WriteBytes(keep, c.input_bytes);
      ADD_FAILURE() << c.label << " (" << c.corruption << "): aerofit " << args << all_problems
                    << "\n  input kept in " << keep
                    << "\n  stderr: " << r.stderr_text.substr(0, 2000);
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ostringstream summary;
  summary << runs << " runs in " << seconds << " s (slowest " << slowest << " s: " << slowest_label
          << "); exit codes:";
  for (const auto& [sub, codes] : exits) {
    summary << " " << sub << " {";
    for (const auto& [code, n] : codes) summary << " " << code << ":" << n;
    summary << " }";
  }
  std::cout << "[ soak     ] " << summary.str() << "\n";
  RecordProperty("soak", summary.str());
  if (stride == 1) {
    // 56 of them are render and track cases, which need vision.
    EXPECT_GE(runs, AEROFIT_WITH_VISION ? 300 : 244);
  }
  fs::remove_all(*root_ + "/case");
}

}  // namespace
}  // namespace aerofit::testing
