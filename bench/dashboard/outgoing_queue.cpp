// OutgoingQueue: see outgoing_queue.h.

#include <legbench/bench/dashboard/outgoing_queue.h>

#include <algorithm>
#include <utility>

namespace legbench::dashboard {

OutgoingQueue::Push OutgoingQueue::push(Outgoing message) {
  Push result = Push::queued;
  if (message.droppable && droppable_ == max_droppable_) {
    const auto oldest = std::find_if(queue_.begin(), queue_.end(), [](const Outgoing& m) { return m.droppable; });
    queue_.erase(oldest);  // there is one: droppable_ counts them
    --droppable_;
    ++drops_;
    result = Push::dropped_oldest;
  }
  if (queue_.size() >= max_total_) return Push::overflow;
  if (message.droppable) ++droppable_;
  queue_.push_back(std::move(message));
  return result;
}

Outgoing OutgoingQueue::pop() {
  Outgoing front = std::move(queue_.front());
  queue_.pop_front();
  if (front.droppable) --droppable_;
  return front;
}

}  // namespace legbench::dashboard
