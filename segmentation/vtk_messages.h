#pragma once
// Internal to segmentation/ (includes VTK): collects the error texts VTK
// objects would otherwise print to the global output window, so that a reader
// or filter failure becomes a message in a returned error string.
#include <cctype>
#include <string>
#include <vector>

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkNew.h>

namespace coilsim::segmentation {

// Collects the error and warning texts VTK objects would otherwise print to
// the global output window (stderr). With an observer attached, VTK 9 hands
// the text to the observer instead of printing it.
class VtkMessages {
 public:
  VtkMessages() {
    callback_->SetClientData(this);
    callback_->SetCallback(&VtkMessages::OnEvent);
  }
  void Watch(vtkAlgorithm* algorithm) {
    for (vtkObject* object : {static_cast<vtkObject*>(algorithm), static_cast<vtkObject*>(algorithm->GetExecutive())}) {
      object->AddObserver(vtkCommand::ErrorEvent, callback_);
      object->AddObserver(vtkCommand::WarningEvent, callback_);
    }
  }
  bool has_error() const { return !errors_.empty() || pipeline_failed_; }
  // The first error of the reader / writer itself, shortened to its message
  // (VTK prefixes source file and line); else the pipeline's bare failure.
  std::string first_error() const {
    return errors_.empty() ? std::string("VTK gave no reason") : errors_.front();
  }

 private:
  static void OnEvent(vtkObject*, unsigned long event, void* client, void* call) {
    auto* self = static_cast<VtkMessages*>(client);
    if (event != vtkCommand::ErrorEvent || call == nullptr) return;  // warnings are dropped
    std::string text = static_cast<const char*>(call);
    // "ERROR: In <file>, line <n>\n<class> (<ptr>): <message>\n\n" -> "<message>".
    const size_t newline = text.find('\n');
    if (text.rfind("ERROR:", 0) == 0 && newline != std::string::npos) text.erase(0, newline + 1);
    const size_t colon = text.find("): ");
    if (colon != std::string::npos) text.erase(0, colon + 3);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    // The executive's "Algorithm ... returned failure for request: <dump>" adds nothing.
    if (text.find("returned failure for request") != std::string::npos) {
      self->pipeline_failed_ = true;
      return;
    }
    self->errors_.push_back(text);
  }

  vtkNew<vtkCallbackCommand> callback_;
  std::vector<std::string> errors_;
  bool pipeline_failed_ = false;
};

}  // namespace coilsim::segmentation
