/* Compiled with -std=c99 -Wall -Wextra -pedantic -Werror: the public headers
 * must stay clean C99 for every user. */
#include <scm/scm.h>

int main(void)
{
    return scm_version() == SCM_VERSION ? 0 : 1;
}
