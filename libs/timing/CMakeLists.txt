# The clock that decides behaviour, injectable (header only, no dependencies): what the
# problem log, the recorder's snapshot window, status pacing, failover leases, frame gates
# and the supervisor read the time from, and the manual clock their tests advance.
add_library(msk_timing INTERFACE)
add_library(msk::timing ALIAS msk_timing)
target_include_directories(msk_timing INTERFACE include)
