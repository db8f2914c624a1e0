# What every command line of the product shares: the bus options (--vendor, --domain, --config,
# --partition) and how they become a participant's options; a per-muscle service's share of the
# muscles (--muscles, --shard) and its failover group; the line a main prints for an exception
# nothing else handled. CLI11 is Debian's.
find_package(CLI11 REQUIRED)
add_library(msk_cli src/bus_flags.cpp src/share_flags.cpp src/replica_flags.cpp src/main_failure.cpp)
add_library(msk::cli ALIAS msk_cli)
target_include_directories(msk_cli PUBLIC include)
target_link_libraries(msk_cli PUBLIC msk::bus msk::model msk::runtime CLI11::CLI11 PRIVATE msk_warnings)
