#include "study/study_method.h"

#include <algorithm>
#include <cctype>

#include "common/csv_line.h"
#include "common/error.h"

namespace mdvae {
namespace {

constexpr const char* kKnown =
    "noisy, regression, optimize[:N], finetune-clip[:N], gaussian, savgol, one-euro, butterworth, kalman, baselines";

const BaselineKind kAllBaselines[] = {BaselineKind::kGaussian, BaselineKind::kSavitzkyGolay, BaselineKind::kOneEuro,
                                      BaselineKind::kButterworth, BaselineKind::kKalman};

bool IsNumber(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

StudyMethod DenoiseMethod(DenoiseMode mode, const std::string& budget, const std::string& where) {
  StudyMethod m;
  m.kind = StudyMethodKind::kDenoise;
  m.mode = mode;
  if (mode == DenoiseMode::kRegression) {
    if (!budget.empty()) throw MakeError(where, "regression takes no iteration budget, got 'regression:", budget, "'");
    m.name = "regression";
    return m;
  }
  const std::string b = budget.empty() ? (mode == DenoiseMode::kOptimize ? "100" : "50") : budget;
  if (!IsNumber(b) || b.size() > 6) throw MakeError(where, "iteration budget must be a whole number, got '", b, "'");
  m.iterations = std::stoi(b);
  m.name = DenoiseModeName(mode) + ":" + std::to_string(m.iterations);
  return m;
}

}  // namespace

std::string BaselineName(BaselineKind kind) {
  switch (kind) {
    case BaselineKind::kGaussian: return "gaussian";
    case BaselineKind::kSavitzkyGolay: return "savgol";
    case BaselineKind::kOneEuro: return "one-euro";
    case BaselineKind::kButterworth: return "butterworth";
    case BaselineKind::kKalman: return "kalman";
  }
  return "?";
}

std::vector<StudyMethod> ParseStudyMethods(const std::string& list, const std::string& where) {
  std::vector<StudyMethod> out;
  auto add = [&](StudyMethod m) {
    for (const StudyMethod& o : out) {
      if (o.name == m.name) return;
    }
    out.push_back(std::move(m));
  };
  std::string last_mode;  // the mode a bare number continues
  for (const std::string& token : SplitFlagList(list)) {
    if (IsNumber(token)) {
      if (last_mode.empty()) throw MakeError(where, "budget '", token, "' follows no optimize or finetune-clip method");
      add(DenoiseMethod(ParseDenoiseMode(last_mode, where), token, where));
      continue;
    }
    const size_t colon = token.find(':');
    const std::string head = token.substr(0, colon);
    const std::string budget = colon == std::string::npos ? "" : token.substr(colon + 1);
    last_mode.clear();
    if (head == "regression" || head == "optimize" || head == "finetune-clip") {
      add(DenoiseMethod(ParseDenoiseMode(head, where), budget, where));
      if (head != "regression") last_mode = head;
      continue;
    }
    if (!budget.empty()) throw MakeError(where, "method '", head, "' takes no ':' budget");
    if (head == "noisy") {
      StudyMethod m;
      m.name = "noisy";
      add(m);
      continue;
    }
    bool found = head == "baselines";
    for (BaselineKind k : kAllBaselines) {
      if (head == "baselines" || head == BaselineName(k)) {
        StudyMethod m;
        m.kind = StudyMethodKind::kBaseline;
        m.baseline = k;
        m.name = BaselineName(k);
        add(m);
        found = true;
      }
    }
    if (!found) throw MakeError(where, "unknown method '", head, "' (", kKnown, ")");
  }
  if (out.empty()) throw MakeError(where, "no method given (", kKnown, ")");
  return out;
}

bool NeedsModel(const std::vector<StudyMethod>& methods) {
  return std::any_of(methods.begin(), methods.end(),
                     [](const StudyMethod& m) { return m.kind == StudyMethodKind::kDenoise; });
}

}  // namespace mdvae
