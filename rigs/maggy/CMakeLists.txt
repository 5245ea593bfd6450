# The solenoid-stabilised levitating magnet, Maggy (seed 001). Pure models (no DDS):
#   plant/          Biot–Savart fields, 12-state Newton–Euler model; maglev-model   maglev_maggy
#   field_sensors/  3-axis Hall sensors                                           maglev_field_sensors
#   hbridge/        H-bridge solenoid drivers                                      maglev_hbridge
#   controller/     LQR + Kalman design and the controller; maglev-design          maglev_maggy_controller
#   shadow/         the shadow plant beside a run: predicted readings, residuals     maglev_maggy_shadow
# and its registry bindings (include/, src/). The physical rig's serial bridge is a process:
# services/rig (its protocol library links this rig's signals); its emulator tools/rig_emulator.
add_subdirectory(plant)
add_subdirectory(field_sensors)
add_subdirectory(hbridge)
add_subdirectory(controller)
add_subdirectory(shadow)
# Its DDS types and scenario messages.
maglev_rig_idl(maglev_maggy_idl maggy_idl_files ${CMAKE_CURRENT_SOURCE_DIR}/idl/maglev_maggy.idl)
maglev_rig_proto(${CMAKE_CURRENT_SOURCE_DIR}/proto/maglev_maggy.proto)
maglev_rig_bindings(maggy MODELS maglev_maggy maglev_field_sensors maglev_hbridge
  maglev_maggy_controller maglev_maggy_shadow)
# The physical rig's bridge configuration (services/rig) is one of its kinds.
target_link_libraries(maglev_rig_maggy PUBLIC maglev_maggy_idl maglev_rig)
