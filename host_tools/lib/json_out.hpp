#pragma once
// Shared JSON helpers for the CLI: lossless doubles and Eigen vectors as arrays.
#include <nlohmann/json.hpp>

#include <Eigen/Core>

namespace pavise_host {

template <typename Derived>
nlohmann::json to_json_array(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace pavise_host
