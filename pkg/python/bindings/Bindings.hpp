// The parts of the _simplifiedfluid module, one topic each; module.cpp calls them in order.
#pragma once

namespace sfe::py {

void registerReports(); // LocateReport, LevelReport, DragReport, StepReport (ReportBindings.cpp)
void registerSettings(); // the drag laws' parameters (SettingsBindings.cpp)
void registerModel();   // FluidModel: settings, group, grid and output fields (ModelBindings.cpp)
void registerBridges(); // the step on either bridge, the native bridge and the native step (BridgeBindings.cpp)

} // namespace sfe::py
