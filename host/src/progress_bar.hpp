#pragma once
// A one-line progress bar on a terminal's stderr; silent when stderr is not a terminal.

#include <string>

namespace vigil::host {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  void update(int done, int total);

 private:
  std::string label_;
  bool enabled_;
  int last_percent_ = -1;
};

}  // namespace vigil::host
