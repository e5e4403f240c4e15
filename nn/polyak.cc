#include "nn/polyak.h"

#include "base/check.h"

namespace ctxrl::nn {
namespace {

void CheckSameLayout(const ParameterSet& a, const ParameterSet& b, const char* what) {
  CTXRL_CHECK_EQ(a.size(), b.size()) << what << ": parameter counts differ";
  for (int i = 0; i < a.size(); ++i) {
    const ParameterSet::Entry& x = a.entries()[static_cast<size_t>(i)];
    const ParameterSet::Entry& y = b.entries()[static_cast<size_t>(i)];
    CTXRL_CHECK(x.name == y.name) << what << ": parameter " << i << " is '" << x.name
                                  << "' in the source and '" << y.name << "' in the target";
    CTXRL_CHECK(x.var.shape() == y.var.shape())
        << what << ": '" << x.name << "' is " << x.var.ShapeString() << " in the source and "
        << y.var.ShapeString() << " in the target";
  }
}

}  // namespace

void PolyakUpdate(const ParameterSet& online, const ParameterSet& target, double tau) {
  CTXRL_CHECK(tau >= 0.0 && tau <= 1.0) << "PolyakUpdate tau " << tau;
  CheckSameLayout(online, target, "PolyakUpdate");
  const float t = static_cast<float>(tau), keep = static_cast<float>(1.0 - tau);
  for (size_t i = 0; i < online.entries().size(); ++i) {
    auto y = target.entries()[i].var.value().array();
    y = keep * y + t * online.entries()[i].var.value().array();
  }
}

void CopyParameters(const ParameterSet& from, const ParameterSet& to) {
  CheckSameLayout(from, to, "CopyParameters");
  for (size_t i = 0; i < from.entries().size(); ++i) {
    to.entries()[i].var.value().CopyFrom(from.entries()[i].var.value());
  }
}

}  // namespace ctxrl::nn
