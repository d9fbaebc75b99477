#pragma once
#include <cstddef>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "../execution/policy.hpp"
#include "evaluate.hpp"

namespace raycontact {

/// One evaluation of a batch: a pair at a pose, with the caller's per-face fields and cache (both
/// nullable: without fields a scratch is used, without a cache none is).
template <class T, class TreeKind = WideTree<T>>
struct ContactJob {
  const ContactPair<T, TreeKind>* pair = nullptr;
  Pose<T> pose = Pose<T>::Identity();
  ContactFields<T>* fields = nullptr;
  ContactCache* cache = nullptr;
};

/// Evaluates every job; report i is job i's. Jobs are spread over the policy's threads, each
/// evaluated on one thread (its faces in order), so every report equals evaluate(seq, ...) of its
/// job alone, bit for bit, whatever the policy. Two jobs must not share fields or a cache.
template <class SumScalar = double, class Policy, class T, class TreeKind>
std::vector<ContactReport<T>> evaluate_batch(const ExecutionPolicy<Policy>& policy,
                                             const std::vector<ContactJob<T, TreeKind>>& jobs) {
  for (const ContactJob<T, TreeKind>& j : jobs)
    if (!j.pair) throw Error("evaluate_batch: a job has no pair");
  std::vector<ContactReport<T>> out(jobs.size());
  auto run = [&](std::size_t b, std::size_t e) {
    ContactFields<T> scratch;
    for (std::size_t i = b; i < e; ++i) {
      const ContactJob<T, TreeKind>& j = jobs[i];
      out[i] = evaluate<SumScalar>(seq, *j.pair, j.pose, j.fields ? *j.fields : scratch, j.cache);
    }
  };
  if constexpr (std::is_same_v<Policy, ParallelPolicy>) {  // a job per item, not per face
    for_each_range(ParallelPolicy(policy.derived().thread_count(), 1), jobs.size(), run);
  } else {
    for_each_range(policy.derived(), jobs.size(), run);
  }
  return out;
}

/// One pair at many independent poses (no cache): report i is pose i's; with `fields`, fields i
/// holds its per-face results (resized to the poses). Equal to evaluate(seq, ...) of each pose.
template <class SumScalar = double, class Policy, class T, class TreeKind>
std::vector<ContactReport<T>> evaluate_batch(const ExecutionPolicy<Policy>& policy,
                                             const ContactPair<T, TreeKind>& pair,
                                             const std::vector<Pose<T>>& poses,
                                             std::vector<ContactFields<T>>* fields = nullptr) {
  std::vector<ContactJob<T, TreeKind>> jobs(poses.size());
  if (fields) fields->resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i)
    jobs[i] = {&pair, poses[i], fields ? &(*fields)[i] : nullptr, nullptr};
  return evaluate_batch<SumScalar>(policy, jobs);
}

}  // namespace raycontact
