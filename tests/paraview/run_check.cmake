# Runs the thrown-block deck (decks/verification) with a short end time, then checks its .pvd in pvbatch.
# -DADAPTSPH_EXE -DPVBATCH -DDECK -DSCRIPT -DOUT
set(end_time 0.1)     # s
set(interval 0.02)    # s
set(spacing 0.001)    # m
set(density 7700)     # kg/m^3
set(gravity 9.81)     # m/s^2
set(nx 50)
set(ny 10)
math(EXPR npoints "${nx} * ${ny}")

file(REMOVE_RECURSE "${OUT}")
# Everything the checks rely on is set here, so an edit of the deck's numbers cannot break them.
execute_process(
  COMMAND "${ADAPTSPH_EXE}" run "${DECK}"
          "Problem/output_directory=${OUT}"
          "Problem/end_time=${end_time} s"
          "Outputs/particles/interval=${interval} s"
          "Geometry/block/size=${nx} mm ${ny} mm"
          "Geometry/block/spacing=${spacing} m"
          "Geometry/block/density=${density} kg/m^3"
          "Conditions/gravity/acceleration=0 -${gravity} m/s^2"
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "adaptsph run failed (exit ${rc})")
endif()

execute_process(
  COMMAND "${PVBATCH}" --force-offscreen-rendering "${SCRIPT}"
          --pvd "${OUT}/particles.pvd" --end-time ${end_time} --interval ${interval}
          --spacing ${spacing} --density ${density} --gravity ${gravity} --points ${npoints}
          --smoothing-length-factor 1.2
          --arrays velocity density mass h level id group
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_pvd.py failed in pvbatch (exit ${rc})")
endif()
file(REMOVE_RECURSE "${OUT}")
