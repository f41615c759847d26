#pragma once
// How a task travels in MpiEvaluator's Generation message: TaskWire<Task>::kBytes bytes,
// written by write(task, out) and read back by read(in). The default is the task's own
// bytes, for a trivially copyable task (a walk's WalkingTask: its 6 doubles in declaration
// order); a task that holds pointers or containers specializes TaskWire in the user's code:
//   template <> struct romrl::learn::TaskWire<MyTask> {
//     static constexpr std::size_t kBytes = …;
//     static void write(const MyTask& t, char* out) noexcept;
//     static MyTask read(const char* in);
//   };
// Every rank checks at construction that the others use the same kBytes.
#include <cstddef>
#include <cstring>
#include <type_traits>

namespace romrl::learn {

template <class Task>
struct TaskWire {
  static_assert(std::is_trivially_copyable_v<Task> && std::is_default_constructible_v<Task>,
                "romrl::learn::TaskWire<Task>: the task is not trivially copyable; specialize TaskWire for it "
                "(kBytes, write, read) to send it to other MPI ranks");
  static constexpr std::size_t kBytes = sizeof(Task);
  static void write(const Task& t, char* out) noexcept { std::memcpy(out, &t, sizeof(Task)); }
  static Task read(const char* in) noexcept {
    Task t;
    std::memcpy(&t, in, sizeof(Task));
    return t;
  }
};

}  // namespace romrl::learn
