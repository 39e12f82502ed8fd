// The improver's cell store: adding, killing and unlinking cells with their stars and change
// stamps, and the journal that takes a composite operation back.
// Part of core/refine/improve.cpp's translation unit (see improver.h).
#pragma once

#include "core/refine/improver.h"

namespace amesh::refine::detail {

template <int D>
Index ImproverD<D>::add(const Cell& cell, Index region, Index parent) {
  const auto id = static_cast<Index>(c_.size());
  c_.push_back(cell);
  reg_.push_back(region);
  parent_.push_back(parent);
  alive_.push_back(1);
  q_.push_back(evaluate(cell));
  for (Index v : cell) {
    star_[v].push_back(id);
    if (touched_.size() <= static_cast<std::size_t>(v)) touched_.resize(static_cast<std::size_t>(v) + 1, 0);
    stamp(v);
  }
  added_.push_back(id);
  ++live_;
  return id;
}

template <int D>
void ImproverD<D>::kill(Index id) {
  if (journal_.on) {
    journal_.killed.push_back(id);
    note_original(id, q_[id]);
  }
  alive_[id] = 0;
  for (Index v : c_[id]) stamp(v);
  unlink(id);
  --live_;
}

// Takes the cell out of its vertices' stars.
template <int D>
void ImproverD<D>::unlink(Index id) {
  for (Index v : c_[id]) {
    auto& s = star_[v];
    const auto it = std::find(s.begin(), s.end(), id);
    if (it != s.end()) {
      *it = s.back();
      s.pop_back();
    }
  }
}

template <int D>
void ImproverD<D>::begin_journal() {
  journal_ = Journal{};
  journal_.on = true;
  journal_.cells = c_.size();
  journal_.points = p_.size();
  journal_.sources = sources_.size();
  journal_.added = added_.size();
  journal_.live = live_;
}

// The lowest value of the cells made or changed since begin_journal().
template <int D>
double ImproverD<D>::journal_after() const {
  double after = HUGE_VAL;
  for (std::size_t id = journal_.cells; id < c_.size(); ++id)
    if (alive_[id]) after = std::min(after, q_[id]);
  for (const auto& [v, old] : journal_.moved)
    for (Index s : star_[v]) after = std::min(after, q_[s]);
  return after;
}

template <int D>
void ImproverD<D>::rollback() {
  journal_.on = false;
  for (std::size_t id = journal_.cells; id < c_.size(); ++id)
    if (alive_[id]) unlink(static_cast<Index>(id));
  c_.resize(journal_.cells);
  reg_.resize(journal_.cells);
  parent_.resize(journal_.cells);
  alive_.resize(journal_.cells);
  q_.resize(journal_.cells);
  for (auto it = journal_.killed.rbegin(); it != journal_.killed.rend(); ++it) {
    const Index id = *it;
    if (static_cast<std::size_t>(id) >= journal_.cells) continue;
    alive_[id] = 1;
    for (Index v : c_[id]) star_[v].push_back(id);
  }
  for (auto it = journal_.moved.rbegin(); it != journal_.moved.rend(); ++it) p_[it->first] = it->second;
  p_.resize(journal_.points);
  star_.resize(journal_.points);
  kind_.resize(journal_.points);
  dir_.resize(journal_.points);
  sources_.resize(journal_.sources);
  // (Restored, not evaluated again: the pass's queue compares values exactly.)
  for (const auto& [id, value] : journal_.values) q_[id] = value;
  for (const auto& [v, stamp] : journal_.stamps)
    if (static_cast<std::size_t>(v) < touched_.size()) touched_[v] = stamp;
  added_.resize(journal_.added);
  live_ = journal_.live;
}

}  // namespace amesh::refine::detail
