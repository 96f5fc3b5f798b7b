#pragma once
// A small typed pipeline: one source, stages and one sink, each on its own
// thread, connected by BoundedQueue hand-offs (docs/design.md 6, docs/conventions.md:
// Pipeline and threads).
//
//   Pipeline pipeline(options);
//   auto frames = pipeline.AddSource(video);            // video.Next() -> std::optional<VideoFrame>
//   auto detections = pipeline.AddStage(detector, frames);  // detector.Process(VideoFrame) -> Detection
//   pipeline.AddSink(writer, detections);                // writer.Process(Detection) -> void
//   PipelineStats stats = pipeline.Run(&g_stop_requested);
//
// A source is any class with `std::optional<T> Next()` (std::nullopt = end of
// stream); a stage any class with `Out Process(In)`; a sink any class with
// `void Process(In)`. Each may have `void Finish()`, which runs once on the
// stage's thread when its loop ends, however it ends (end of stream, error,
// stop request), so writers can close their files. Stages are owned by the
// caller and must outlive Run(); tests call Process() directly without
// threads.
//
// Why threads and queues rather than tbb::parallel_pipeline: every stage of
// this product is stateful and serial (background model, particle filter,
// GL renderer whose context is bound to one thread, writers), so TBB's
// parallel filters would not be used, while a live camera needs a hand-off
// that drops the oldest frame instead of waiting for a token, and the GL
// stage needs thread affinity that TBB's filters do not give.
//
// Stop, from source to sink: at end of stream (or when *stop_requested is
// set, checked before every Next()) the source closes its output; each stage
// drains its input, closes its output, runs Finish() and its thread ends.
// Offline mode loses no item and keeps the order. Live mode drops the oldest
// queued item at the source hand-off instead of blocking the source. When the
// source's Next() throws (a read error), the stream ends there: the items
// already read go on through every stage (so the outputs hold every frame
// before the failure), then Run() rethrows the exception. When a stage's
// Process or any Finish throws, the first exception is kept, every queue is
// closed and cleared so the other stages stop at their next hand-off, all
// threads are joined, and Run() rethrows that exception; it wins over a
// source error, since it means the frames before that error were not all
// processed.

#include <atomic>
#include <concepts>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "vision/bounded_queue.h"

namespace hgpt::vision {

enum class PipelineMode {
  kOffline,  // every hand-off blocks when full: no item lost, order kept
  kLive,     // the source hand-off drops its oldest item instead of blocking
};

struct PipelineOptions {
  // Items held by each hand-off queue (> 0). Small values keep the latency
  // and memory low; a few items absorb per-frame jitter between stages.
  int queue_capacity = 4;
  // kOffline for files, kLive for cameras.
  PipelineMode mode = PipelineMode::kOffline;

  // False (with the reason in *error unless error is null) when a field is out of range.
  bool Check(std::string* error) const;
};

// Counts of a finished Run() (all written by one thread, read after join).
struct PipelineStats {
  uint64_t num_source_items = 0;  // items returned by the source's Next()
  uint64_t num_dropped = 0;       // dropped at the source hand-off (live mode)
  uint64_t num_sink_items = 0;    // items the sink processed
  bool stop_requested = false;    // the run ended because *stop_requested was set
};

namespace internal {

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

}  // namespace internal

// `source.Next()` returns std::optional<item>.
template <typename S>
concept PipelineSource = requires(S& s) {
  requires internal::IsOptional<std::remove_cvref_t<decltype(s.Next())>>::value;
};
template <typename S>
using SourceItemType = typename std::remove_cvref_t<decltype(std::declval<S&>().Next())>::value_type;

// `stage.Process(In)` exists; its return type is the stage's output.
template <typename S, typename In>
concept PipelineStage = requires(S& s, In in) { s.Process(std::move(in)); };
template <typename S, typename In>
using StageOutputType = std::remove_cvref_t<decltype(std::declval<S&>().Process(std::declval<In>()))>;

// The output of an added source or stage; give it to the next AddStage/AddSink.
template <typename T>
class PipelinePort {
 public:
  using ItemType = T;

 private:
  friend class Pipeline;
  std::shared_ptr<BoundedQueue<T>> queue_;
  size_t port_id_ = 0;
};

class Pipeline {
 public:
  // Throws OptionsError when options.Check() fails.
  explicit Pipeline(PipelineOptions options);
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Adds the source (exactly one per pipeline). Throws std::logic_error when
  // a source was already added.
  template <PipelineSource Source>
  PipelinePort<SourceItemType<Source>> AddSource(Source& source);

  // Adds a stage reading `input` (each port feeds exactly one stage or sink).
  template <typename Stage, typename In>
    requires PipelineStage<Stage, In> && (!std::is_void_v<StageOutputType<Stage, In>>)
  PipelinePort<StageOutputType<Stage, In>> AddStage(Stage& stage, PipelinePort<In> input);

  // Adds the sink (exactly one) reading `input`; its Process() may return
  // anything (the value is discarded).
  template <typename Sink, typename In>
    requires PipelineStage<Sink, In>
  void AddSink(Sink& sink, PipelinePort<In> input);

  // Runs every stage on its own thread until end of stream, an error or a
  // stop request (`stop_requested` may be null; the app's SIGINT handler may
  // set it). Rethrows the first stage exception. Callable once; throws
  // std::logic_error when the graph is incomplete or Run() was already called.
  PipelineStats Run(const std::atomic<bool>* stop_requested = nullptr);

 private:
  struct Node {
    std::function<void()> body;          // the stage's loop
    std::function<void()> close_output;  // normal end: lets downstream drain
    std::function<void()> finish;        // the stage's Finish(), may be empty
  };

  // Shared by the node threads during Run().
  class RunState {
   public:
    // Keeps the first exception, closes and clears every queue.
    void Fail(std::exception_ptr error);
    bool Aborted() const { return aborted_.load(std::memory_order_acquire); }
    std::exception_ptr FirstError();
    std::vector<std::function<void()>> abort_queues;

   private:
    std::atomic<bool> aborted_{false};
    std::mutex mutex_;
    std::exception_ptr first_error_;
  };

  template <typename T>
  PipelinePort<T> NewPort();
  template <typename T>
  std::shared_ptr<BoundedQueue<T>> Consume(const PipelinePort<T>& port, const char* what);

  template <typename S>
  static std::function<void()> FinishOf(S& s) {
    if constexpr (requires { s.Finish(); }) {
      return [&s] { s.Finish(); };
    } else {
      return {};
    }
  }

  PipelineOptions options_;
  std::vector<Node> nodes_;
  std::vector<bool> port_consumed_;
  bool has_source_ = false;
  bool has_sink_ = false;
  bool ran_ = false;
  RunState state_;
  const std::atomic<bool>* stop_requested_ = nullptr;
  bool stopped_by_request_ = false;
  std::exception_ptr source_error_;  // written by the source thread, read after join
  uint64_t num_source_items_ = 0;
  uint64_t num_sink_items_ = 0;
  std::function<uint64_t()> num_dropped_;
};

// A single-slot mailbox: the pipeline's last stage puts its latest result,
// the GUI thread takes it when it draws (docs/conventions.md: Pipeline and threads).
template <typename T>
class Mailbox {
 public:
  // Replaces the held value (an untaken older value is discarded).
  void Put(T value) {
    std::lock_guard lock(mutex_);
    value_ = std::move(value);
  }
  // The value put since the last Take(), or std::nullopt; never waits.
  std::optional<T> Take() {
    std::lock_guard lock(mutex_);
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }

 private:
  std::mutex mutex_;
  std::optional<T> value_;
};

// ---------------------------------------------------------------------------
// Implementation of the templates.

template <typename T>
PipelinePort<T> Pipeline::NewPort() {
  if (ran_) throw std::logic_error("Pipeline: cannot add stages after Run()");
  PipelinePort<T> port;
  port.queue_ = std::make_shared<BoundedQueue<T>>(static_cast<size_t>(options_.queue_capacity));
  port.port_id_ = port_consumed_.size();
  port_consumed_.push_back(false);
  state_.abort_queues.push_back([q = port.queue_] { q->CloseAndClear(); });
  return port;
}

template <typename T>
std::shared_ptr<BoundedQueue<T>> Pipeline::Consume(const PipelinePort<T>& port, const char* what) {
  if (ran_) throw std::logic_error("Pipeline: cannot add stages after Run()");
  if (!port.queue_ || port.port_id_ >= port_consumed_.size())
    throw std::logic_error(std::string("Pipeline: ") + what + " given a port of no pipeline");
  if (port_consumed_[port.port_id_])
    throw std::logic_error(std::string("Pipeline: ") + what + " given a port that already feeds a stage");
  port_consumed_[port.port_id_] = true;
  return port.queue_;
}

template <PipelineSource Source>
PipelinePort<SourceItemType<Source>> Pipeline::AddSource(Source& source) {
  using T = SourceItemType<Source>;
  if (has_source_) throw std::logic_error("Pipeline: a pipeline has exactly one source");
  has_source_ = true;
  PipelinePort<T> port = NewPort<T>();
  std::shared_ptr<BoundedQueue<T>> out = port.queue_;
  const bool live = options_.mode == PipelineMode::kLive;
  Node node;
  node.body = [this, &source, out, live] {
    while (!state_.Aborted()) {
      if (stop_requested_ != nullptr && stop_requested_->load(std::memory_order_acquire)) {
        stopped_by_request_ = true;
        break;
      }
      std::optional<T> item;
      try {
        item = source.Next();
      } catch (...) {
        source_error_ = std::current_exception();  // rethrown by Run() once the stages have drained
        break;
      }
      if (!item) break;
      ++num_source_items_;
      const bool pushed = live ? out->PushDropOldest(std::move(*item)) : out->Push(std::move(*item));
      if (!pushed) break;
    }
  };
  node.close_output = [out] { out->Close(); };
  node.finish = FinishOf(source);
  nodes_.push_back(std::move(node));
  num_dropped_ = [out] { return out->NumDropped(); };
  return port;
}

template <typename Stage, typename In>
  requires PipelineStage<Stage, In> && (!std::is_void_v<StageOutputType<Stage, In>>)
PipelinePort<StageOutputType<Stage, In>> Pipeline::AddStage(Stage& stage, PipelinePort<In> input) {
  using Out = StageOutputType<Stage, In>;
  std::shared_ptr<BoundedQueue<In>> in = Consume(input, "AddStage");
  PipelinePort<Out> port = NewPort<Out>();
  std::shared_ptr<BoundedQueue<Out>> out = port.queue_;
  Node node;
  node.body = [this, &stage, in, out] {
    while (std::optional<In> item = in->Pop()) {
      if (state_.Aborted()) break;
      if (!out->Push(stage.Process(std::move(*item)))) break;
    }
  };
  node.close_output = [out] { out->Close(); };
  node.finish = FinishOf(stage);
  nodes_.push_back(std::move(node));
  return port;
}

template <typename Sink, typename In>
  requires PipelineStage<Sink, In>
void Pipeline::AddSink(Sink& sink, PipelinePort<In> input) {
  if (has_sink_) throw std::logic_error("Pipeline: a pipeline has exactly one sink");
  std::shared_ptr<BoundedQueue<In>> in = Consume(input, "AddSink");
  has_sink_ = true;
  Node node;
  node.body = [this, &sink, in] {
    while (std::optional<In> item = in->Pop()) {
      if (state_.Aborted()) break;
      sink.Process(std::move(*item));
      ++num_sink_items_;
    }
  };
  node.close_output = [] {};
  node.finish = FinishOf(sink);
  nodes_.push_back(std::move(node));
}

}  // namespace hgpt::vision
