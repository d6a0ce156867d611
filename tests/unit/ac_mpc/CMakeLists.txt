# Unit tests of the ac_mpc controller core (plugins/controllers/ac_mpc): the network reduction
# and the AC problem's predictions against the load flow.
evgrid_add_test(evgrid_ac_mpc_tests SOURCES test_ac_mpc.cpp LIBS evgrid_ac_mpc_core evgrid_grid LABELS unit)
