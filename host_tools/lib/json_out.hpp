#pragma once
// Shared JSON helpers for the CLI: lossless doubles and Eigen vectors as arrays.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace pavise_host {

//! An Eigen vector as a JSON array of doubles (nlohmann prints the shortest round-trip form: lossless).
//! Json = nlohmann::json, or nlohmann::ordered_json where the caller keeps insertion order.
template <typename Json = nlohmann::json, typename Derived>
Json to_json_array(const Eigen::MatrixBase<Derived>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace pavise_host
