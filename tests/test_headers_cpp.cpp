// Compiled as C++ with -Wall -Wextra -pedantic -Werror: the public headers
// must be usable from C++ (extern "C", no C-only constructs).
#include <scm/scm.h>

int main()
{
    scm_complex_def def = scm_complex_default_def();
    return (scm_version() == SCM_VERSION && def.struct_size == sizeof def) ? 0 : 1;
}
