# The CPU reference interpreter. It uses the Plan type of validate (MakePlan itself is called
# by the caller), so validate is linked when it exists.
set(_reference_deps ps1x_common ps1x_asm ps1x_profile fmt::fmt glm::glm)
if(TARGET ps1x_validate)
  list(APPEND _reference_deps ps1x_validate)
endif()
ps1x_module(reference ${_reference_deps})
