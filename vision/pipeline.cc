#include "vision/pipeline.h"

#include <thread>

#include "core/common/error.h"
#include "core/common/check_option.h"

namespace hgpt::vision {

bool PipelineOptions::Check(std::string* error) const {
  if (queue_capacity <= 0)
    return FailCheck(error, "queue_capacity must be > 0 (got " + std::to_string(queue_capacity) + ")");
  if (mode != PipelineMode::kOffline && mode != PipelineMode::kLive)
    return FailCheck(error,
                               "mode must be kOffline or kLive (got " + std::to_string(static_cast<int>(mode)) + ")");
  return true;
}

Pipeline::Pipeline(PipelineOptions options) : options_(options) { ThrowIfInvalid(options_); }

void Pipeline::RunState::Fail(std::exception_ptr error) {
  {
    std::lock_guard lock(mutex_);
    if (!first_error_) first_error_ = error;
  }
  aborted_.store(true, std::memory_order_release);
  for (const auto& abort : abort_queues) abort();
}

std::exception_ptr Pipeline::RunState::FirstError() {
  std::lock_guard lock(mutex_);
  return first_error_;
}

PipelineStats Pipeline::Run(const std::atomic<bool>* stop_requested) {
  if (ran_) throw std::logic_error("Pipeline: Run() can be called once");
  if (!has_source_) throw std::logic_error("Pipeline: no source was added");
  if (!has_sink_) throw std::logic_error("Pipeline: no sink was added");
  for (size_t i = 0; i < port_consumed_.size(); ++i) {
    if (!port_consumed_[i])
      throw std::logic_error("Pipeline: the output of node " + std::to_string(i) + " feeds nothing");
  }
  ran_ = true;
  stop_requested_ = stop_requested;

  std::vector<std::thread> threads;
  threads.reserve(nodes_.size());
  try {
    for (Node& node : nodes_) {
      threads.emplace_back([this, &node] {
        try {
          node.body();
        } catch (...) {
          state_.Fail(std::current_exception());
        }
        node.close_output();
        if (node.finish) {
          try {
            node.finish();
          } catch (...) {
            state_.Fail(std::current_exception());
          }
        }
      });
    }
  } catch (...) {
    // Thread creation failed: stop the threads already running.
    state_.Fail(std::current_exception());
  }
  for (std::thread& t : threads) t.join();

  if (std::exception_ptr error = state_.FirstError()) std::rethrow_exception(error);
  if (source_error_) std::rethrow_exception(source_error_);
  PipelineStats stats;
  stats.num_source_items = num_source_items_;
  stats.num_dropped = num_dropped_ ? num_dropped_() : 0;
  stats.num_sink_items = num_sink_items_;
  stats.stop_requested = stopped_by_request_;
  return stats;
}

}  // namespace hgpt::vision
