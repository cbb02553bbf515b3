#include "vssga/core/evaluation_rendezvous.hpp"

#include <algorithm>
#include <exception>
#include <new>
#include <utility>

namespace vssga::core {

/// One point a run waits for, on its own stack while it waits.
struct EvaluationRendezvous::Request {
  std::span<const double> x;
  EvaluationResult result;
  enum class State { Waiting, Evaluating, Done, OnItsOwn } state = State::Waiting;
  std::exception_ptr error;  // std::bad_alloc of the batch: rethrown to every run in it
};

std::size_t EvaluationRendezvous::points() const {
  const std::lock_guard lock(mutex_);
  return points_;
}

std::size_t EvaluationRendezvous::batches() const {
  const std::lock_guard lock(mutex_);
  return batches_;
}

std::size_t EvaluationRendezvous::waiting(std::string_view key) const {
  const std::lock_guard lock(mutex_);
  const auto table = tables_.find(key);
  return table == tables_.end() ? 0 : table->second.waiting.size();
}

RendezvousProblem::RendezvousProblem(EvaluationRendezvous& rendezvous, std::string key,
                                     const ContainedProblem& own, std::size_t threads)
    : rendezvous_(&rendezvous),
      key_(std::move(key)),
      own_(&own),
      evaluator_(own.inner(), threads) {}

RendezvousProblem::~RendezvousProblem() {
  leave();
}

EvaluationRendezvous::Table& RendezvousProblem::sit() const {
  EvaluationRendezvous::Table& table = rendezvous_->tables_[key_];
  if (!seated_) {
    ++table.seated;
    seated_ = true;
  }
  return table;
}

void RendezvousProblem::join() const {
  const std::lock_guard lock(rendezvous_->mutex_);
  (void)sit();
}

void RendezvousProblem::leave() const {
  const std::lock_guard lock(rendezvous_->mutex_);
  if (!seated_) return;
  seated_ = false;
  const auto table = rendezvous_->tables_.find(key_);
  if (--table->second.seated == 0) {
    rendezvous_->tables_.erase(table);  // nobody waits at it: the leaver was not waiting
  } else {
    table->second.changed.notify_all();  // the others may all be waiting now
  }
}

EvaluationResult RendezvousProblem::evaluate(std::span<const double> x,
                                             EvaluationWorkspace& ws) const {
  using State = EvaluationRendezvous::Request::State;
  if (asking_.exchange(true)) {
    // A second caller meanwhile is not the serial one a seat is for (a batch evaluator's
    // threads retrying a failed chunk point by point): it evaluates on its own.
    return own_->evaluate(x, ws);
  }
  struct Asked {
    std::atomic<bool>& flag;
    ~Asked() { flag.store(false); }
  } asked{asking_};
  EvaluationRendezvous::Request request;
  request.x = x;
  {
    std::unique_lock lock(rendezvous_->mutex_);
    EvaluationRendezvous::Table& table = sit();
    table.waiting.push_back(&request);
    while (request.state == State::Waiting || request.state == State::Evaluating) {
      if (request.state == State::Waiting && !table.evaluating &&
          table.waiting.size() == table.seated) {
        // Everyone seated is waiting: this thread evaluates them all, the lock released (the
        // others are blocked here, so the points they asked for stay put).
        batch_.clear();
        batch_.swap(table.waiting);  // cannot throw; both keep their capacity
        for (EvaluationRendezvous::Request* r : batch_) r->state = State::Evaluating;
        table.evaluating = true;
        lock.unlock();
        const Outcome outcome = lead();
        lock.lock();
        for (std::size_t i = 0; i < batch_.size(); ++i) {
          if (!outcome.each_on_its_own && !outcome.error) batch_[i]->result = results_[i];
          batch_[i]->error = outcome.error;
          batch_[i]->state = outcome.each_on_its_own ? State::OnItsOwn : State::Done;
        }
        table.evaluating = false;
        rendezvous_->points_ += batch_.size();
        ++rendezvous_->batches_;
        table.changed.notify_all();
      } else {
        table.changed.wait(lock);
      }
    }
  }
  if (request.error) std::rethrow_exception(request.error);
  if (request.state == State::OnItsOwn) return own_->evaluate(x, ws);
  return request.result;
}

void RendezvousProblem::evaluate_batch(std::span<const double> points,
                                       std::span<EvaluationResult> out,
                                       EvaluationWorkspace& ws) const {
  leave();  // a batch of the run's own (an IPOP restart): the others need not wait for it
  own_->evaluate_batch(points, out, ws);
}

RendezvousProblem::Outcome RendezvousProblem::lead() const {
  const std::size_t dim = own_->dimension();
  try {
    points_.resize(batch_.size() * dim);
    results_.resize(batch_.size());
    for (std::size_t i = 0; i < batch_.size(); ++i) {
      std::copy(batch_[i]->x.begin(), batch_[i]->x.end(),
                points_.begin() + static_cast<std::ptrdiff_t>(i * dim));
    }
    evaluator_.evaluate(points_, results_);
  } catch (const std::bad_alloc&) {
    return {false, std::current_exception()};  // not a property of the points: all fail
  } catch (...) {
    // A point threw or gave a non-finite cost (BatchEvaluationError): each run evaluates its
    // own point again through its contained problem, which deals with it as it would alone.
    return {true, nullptr};
  }
  return {};
}

}  // namespace vssga::core
