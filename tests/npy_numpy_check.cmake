# Writes one- and many-set .npy files with anisamp and loads them with numpy.load, checking the
# shape and that the values equal the .txt rendering of the same points.
file(MAKE_DIRECTORY ${WORK})
foreach(sets 1 3)
  execute_process(COMMAND ${ANISAMP} sample nrooks -n 17 -d 3 -m ${sets} -s 5 -o ${WORK}/np${sets}.npy
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "anisamp failed: ${rc}")
  endif()
  execute_process(COMMAND ${ANISAMP} sample nrooks -n 17 -d 3 -m ${sets} -s 5 -o ${WORK}/np${sets}.txt)
  if(sets EQUAL 1)
    set(shape "(17, 3)")
  else()
    set(shape "(3, 17, 3)")
  endif()
  execute_process(COMMAND ${PYTHON} -c
    "import numpy as np, sys
a = np.load(sys.argv[1])
assert a.dtype == np.float64, a.dtype
assert str(a.shape) == sys.argv[3], (a.shape, sys.argv[3])
rows = [l.split() for l in open(sys.argv[2]) if not l.startswith('#')]
b = np.array(rows, dtype=np.float64).reshape(a.shape)
assert (a == b).all(), 'values differ'
print('numpy.load ok', a.shape)"
    ${WORK}/np${sets}.npy ${WORK}/np${sets}.txt "${shape}"
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "numpy check failed for ${sets} set(s)")
  endif()
endforeach()
