#pragma once
// The field table of TrackerOptions (core/common/option_table.h): every
// field with its settings key ("tracker" section, and "view_prior" for the
// prior of the view), its command-line flag and the GUI's range.

#include "core/common/option_table.h"
#include "core/tracking/tracker.h"

namespace hgpt {

// The table, built once; the order is the settings file's.
const OptionTable<TrackerOptions>& TrackerFields();

}  // namespace hgpt
