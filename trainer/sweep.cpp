#include "trainer/sweep.hpp"

#include <filesystem>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include "trainer/config_fields.hpp"
#include "trainer/run.hpp"
#include "trainer/run_folder.hpp"
#include "trainer/run_metrics.hpp"

namespace fs = std::filesystem;

namespace tdgr {

namespace {

std::string flag_of(const std::string& key) { return key.rfind("--", 0) == 0 ? key : "--" + key; }

bool is_path_flag(const std::string& flag) { return flag == "--data" || flag == "--reference"; }

const ConfigField& field_of(const std::string& flag, const std::string& where) {
  if (flag == "--threads")
    throw std::runtime_error(where +
                             ": --threads is the sweep's to split between its runs (tdgr sweep --threads)");
  const ConfigField* f = config_field_by_flag(flag);
  if (!f) throw std::runtime_error(where + ": '" + flag + "' is not a flag of tdgr train");
  return *f;
}

// The value as the command line writes it.
std::string flag_text(const json::Value& v) { return v.is_string() ? v.as_string() : json::dump(v, 0); }

// A folder-name piece: letters, digits, '.' and '-' kept, anything else '-'.
std::string name_piece(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-';
    out += keep ? c : '-';
  }
  return out.empty() ? "empty" : out;
}

}  // namespace

SweepSetting make_setting(const std::string& key, const json::Value& value, const std::string& where) {
  const std::string flag = flag_of(key);
  const ConfigField& f = field_of(flag, where);
  const bool text = is_text_field(f);
  if (text ? !value.is_string() : !value.is_number())
    throw std::runtime_error(where + ": " + flag + " expects " + (text ? "a string" : "a number") +
                             ", found " + json::dump(value, 0));
  SweepSetting s{flag, value};
  if (is_path_flag(flag) && !value.as_string().empty())
    s.value = json::Value(fs::absolute(value.as_string()).lexically_normal().string());
  RunConfig scratch;
  try {
    if (const ChoiceMember* choice = std::get_if<ChoiceMember>(&f.member))
      choice->set(scratch, value.as_string());  // its line names the flag and the valid names
    else
      set_field(f, value, scratch);
  } catch (const std::runtime_error& e) {
    const bool names_flag = std::string(e.what()).rfind(flag + ":", 0) == 0;
    throw std::runtime_error(where + ": " + (names_flag ? "" : flag + ": ") + e.what());
  }
  return s;
}

SweepAxis parse_axis(const std::string& text) {
  const std::string where = "--axis " + text;
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::runtime_error(where + ": expected FLAG=VALUE,VALUE,... (e.g. seed=1,2,3)");
  SweepAxis axis;
  axis.flag = flag_of(text.substr(0, eq));
  const bool as_text = is_text_field(field_of(axis.flag, where));
  const std::string list = text.substr(eq + 1);
  size_t start = 0;
  while (start <= list.size()) {
    const size_t comma = std::min(list.find(',', start), list.size());
    const std::string piece = list.substr(start, comma - start);
    json::Value v;
    if (as_text) {
      v = json::Value(piece);
    } else {
      try {
        v = json::parse(piece, where);
      } catch (const std::runtime_error&) {
        throw std::runtime_error(where + ": '" + piece + "' is not a number");
      }
    }
    axis.values.push_back(make_setting(axis.flag, v, where).value);
    start = comma + 1;
  }
  return axis;
}

namespace {

// One axis value as the settings it makes, and its piece of the folder name.
std::vector<SweepSetting> axis_settings(const SweepAxis& a, const json::Value& v) {
  if (!v.is_object()) return {{a.flag, v}};
  std::vector<SweepSetting> out;
  for (const auto& [flag, x] : v.as_object()) out.push_back({flag_of(flag), x});
  return out;
}

std::string axis_name_piece(const SweepAxis& a, const json::Value& v) {
  std::string piece;
  for (const SweepSetting& s : axis_settings(a, v))
    piece += (piece.empty() ? "" : "-") + name_piece(flag_text(s.value));
  return a.flag.substr(2) + "-" + piece;
}

}  // namespace

SweepSpec load_sweep_file(const std::string& path) {
  const json::Value root = json::parse_file(path);
  if (!root.is_object()) throw std::runtime_error(path + ": expected a JSON object");
  SweepSpec spec;
  for (const auto& [key, value] : root.as_object()) {
    const std::string where = path + ": " + key;
    if (key == "preset") {
      spec.preset = value.as_string();
    } else if (key == "settings") {
      for (const auto& [flag, v] : value.as_object())
        spec.settings.push_back(make_setting(flag, v, where + "." + flag));
    } else if (key == "axes") {
      for (const auto& [flag, vs] : value.as_object()) {
        SweepAxis axis{flag_of(flag), {}};
        if (!vs.is_array() || vs.as_array().empty())
          throw std::runtime_error(where + "." + flag + ": expected a non-empty array of values");
        for (size_t i = 0; i < vs.as_array().size(); ++i) {
          const json::Value& v = vs.as_array()[i];
          const std::string at = where + "." + flag + "[" + std::to_string(i) + "]";
          if (!v.is_object()) {
            axis.values.push_back(make_setting(flag, v, at).value);
            continue;
          }
          if (v.as_object().empty()) throw std::runtime_error(at + ": expected flags and their values");
          json::Value checked = json::Value::object();
          for (const auto& [f, x] : v.as_object())
            checked.set(flag_of(f), make_setting(f, x, at + "." + f).value);
          axis.values.push_back(std::move(checked));
        }
        spec.axes.push_back(std::move(axis));
      }
    } else {
      throw std::runtime_error(where + ": unknown key; expected preset, settings and axes");
    }
  }
  return spec;
}

std::vector<SweepPoint> expand_sweep(const SweepSpec& spec) {
  std::set<std::string> axis_flags, axis_names;
  for (const SweepAxis& a : spec.axes) {
    if (!axis_names.insert(a.flag).second)
      throw std::runtime_error("sweep: the axis " + a.flag + " is given twice");
    std::set<std::string> own;
    for (const json::Value& v : a.values)
      for (const SweepSetting& s : axis_settings(a, v)) own.insert(s.flag);
    for (const std::string& f : own)
      if (!axis_flags.insert(f).second) throw std::runtime_error("sweep: two axes set " + f);
  }
  size_t total = 1;
  for (const SweepAxis& a : spec.axes) total *= a.values.size();
  std::vector<SweepPoint> points;
  std::set<std::string> names;
  for (size_t index = 0; index < total; ++index) {
    SweepPoint p;
    for (const SweepSetting& s : spec.settings)
      if (!axis_flags.count(s.flag)) p.settings.push_back(s);
    // index in mixed radix, the first axis slowest
    size_t rest = index, stride = total;
    for (const SweepAxis& a : spec.axes) {
      stride /= a.values.size();
      const json::Value& v = a.values[rest / stride];
      rest %= stride;
      for (const SweepSetting& s : axis_settings(a, v)) p.settings.push_back(s);
      p.name += (p.name.empty() ? "" : "_") + axis_name_piece(a, v);
    }
    if (p.name.empty()) p.name = "run";
    if (!names.insert(p.name).second)
      throw std::runtime_error("sweep: two points are both named '" + p.name +
                               "' (values that differ only in characters a folder name cannot hold)");
    p.config = preset_config(spec.preset);
    for (const SweepSetting& s : p.settings) set_field(*config_field_by_flag(s.flag), s.value, p.config);
    try {
      validate(p.config);
    } catch (const std::exception& e) {
      throw std::runtime_error("sweep: point " + p.name + ": " + e.what());
    }
    points.push_back(std::move(p));
  }
  return points;
}

std::vector<std::string> train_arguments(const SweepSpec& spec, const SweepPoint& point,
                                         const std::string& run_dir, int threads) {
  std::vector<std::string> args{"train", "--continue", "--out", run_dir, "--preset", spec.preset};
  for (const SweepSetting& s : point.settings) {
    args.push_back(s.flag);
    args.push_back(flag_text(s.value));
  }
  if (threads > 0) {
    args.push_back("--threads");
    args.push_back(std::to_string(threads));
  }
  args.push_back("--quiet");
  return args;
}

std::string shell_quote(const std::string& word) {
  bool plain = !word.empty();
  for (char c : word)
    plain = plain && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      std::string("-_./=:,+@%").find(c) != std::string::npos);
  if (plain) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

RunStatus run_status(const std::string& run_dir) {
  const RunFolder folder(run_dir);
  RunStatus st;
  if (fs::exists(folder.metrics_path())) {
    try {
      const RunMetrics m = load_run_metrics(run_dir);
      st.state = m.complete ? RunState::complete : RunState::stopped;
      st.stages_done = m.stages_done();
      st.stages = static_cast<int>(m.stages.size());
      st.average_success = m.summary.average_success;
      return st;
    } catch (const std::exception&) {
      // unreadable: the run resumes from its checkpoints and rewrites it
    }
  }
  if (fs::is_directory(run_dir) && folder.checkpoint_dir_in_use()) st.state = RunState::stopped;
  return st;
}

std::string other_configuration(const SweepPoint& point, const std::string& run_dir) {
  const RunFolder folder(run_dir);
  if (!fs::exists(folder.config_path())) return "";
  try {
    return run_configuration_difference(config_from_json(json::parse_file(folder.config_path())),
                                        point.config, run_dir);
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace tdgr
