#include "sailtraj/scenarios/cli/cli_parse_hint.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace sailtraj::cli {

int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diag = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {

// A word that is a flag rather than a value: "-x..." or "--x...", not a number like -80.
bool LooksLikeFlag(const std::string& w) {
  if (w.size() < 2 || w[0] != '-') return false;
  const char c = w[1] == '-' ? (w.size() > 2 ? w[2] : '\0') : w[1];
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}

bool Knows(const CLI::App& app, const std::string& flag) {
  for (const CLI::Option* o : app.get_options())
    if (o->check_name(flag)) return true;
  return false;
}

}  // namespace

std::string ParseErrorHint(const CLI::App& app, const std::vector<std::string>& args) {
  // The subcommand: the first word that names one (options of the top level come first).
  const CLI::App* sub = nullptr;
  size_t first = 0;
  for (; first < args.size() && !sub; ++first) {
    for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
      if (s->check_name(args[first])) sub = s;
  }
  if (!sub) return "(run 'sailtraj --help' or 'sailtraj <command> --help')\n";
  std::string out;
  for (size_t k = first; k < args.size(); ++k) {
    if (!LooksLikeFlag(args[k])) continue;
    const std::string flag = args[k].substr(0, args[k].find('='));
    if (Knows(*sub, flag) || Knows(app, flag)) continue;
    out += "unknown flag " + flag + " for 'sailtraj " + sub->get_name() + "'";
    std::string best;
    int best_d = 3;  // suggest within edit distance 2
    if (flag.rfind("--", 0) == 0) {
      for (const CLI::Option* o : sub->get_options()) {
        for (const std::string& name : o->get_lnames()) {
          const int d = EditDistance(flag, "--" + name);
          if (d < best_d) best_d = d, best = "--" + name;
        }
      }
    }
    if (!best.empty()) out += " (did you mean " + best + "?)";
    out += "\n";
  }
  return out + "(run 'sailtraj " + sub->get_name() + " --help')\n";
}

}  // namespace sailtraj::cli
