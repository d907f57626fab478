#pragma once
// The exit codes of both programs, eyecontactd and eyecontact (their --help and man pages list
// them). The numbers above 64 follow sysexits.h, so a service manager or a script can tell a
// bad config from a busy port from a bug.

namespace eyecontact {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,     // eyecontact: the device, the input or the check failed
  kExitUsage = 2,       // bad flag or flag value (a usage message is printed)
  kExitSoftware = 70,   // internal error
  kExitCantCreate = 73,  // session folder, record or a device cannot be set up (e.g. busy port)
  kExitIoError = 74,    // the session ran but records were lost
  kExitConfig = 78,     // config file invalid (file, line, key and the allowed values printed)
  kExitModel = 79,      // eyecontact head/head-truth: a vision model is missing or unreadable
};

}  // namespace eyecontact
