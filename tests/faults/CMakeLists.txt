# The fault campaign (fault_campaign.py; issue 12): a short version in the suite (one fault of
# each kind plus one, ~30 s); the full one is a separate command (several minutes):
#   tests/faults/fault_campaign.py --bin build/dev/bin --faults 108 --seed 1
# The script runs as its #! line says (/usr/bin/python3, Debian's, which has python3-h5py).
add_test(NAME FaultCampaign.Short
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_campaign.py --bin $<TARGET_FILE_DIR:coupler>
                 --faults 10 --seed 1 --work ${CMAKE_CURRENT_BINARY_DIR}/campaign)
set_tests_properties(FaultCampaign.Short PROPERTIES TIMEOUT 300 LABELS faults)
