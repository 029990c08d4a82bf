# Each part of this folder describes its targets in its own *.cmake file (one per robot / program
# family), so that parts can be added without touching each other.
file(GLOB parts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT parts)
foreach(part IN LISTS parts)
  include(${part})
endforeach()
