# Soak: hundreds of short episodes and repeated scenario reloads in one process
# against real SUMO, with resident memory growth bounded. Label `soak`; ~10 s in Release.
if(GRL_HAVE_SUMO)
  grl_add_doctest(soak SOURCES test_soak.cpp LIBS grl::sumo LABELS "soak;sumo")
else()
  grl_missing("soak is not built: it needs SUMO (grl::sumo, see GRL_WITH_SUMO)")
endif()
