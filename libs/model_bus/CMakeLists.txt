# The patient model on the bus: its parts published, and a model assembled from them.
add_library(msk_model_bus src/model_bus.cpp)
add_library(msk::model_bus ALIAS msk_model_bus)
target_include_directories(msk_model_bus PUBLIC include)
target_link_libraries(msk_model_bus PUBLIC msk::model msk::bus PRIVATE msk_warnings)
