#include <gsl/gsl_errno.h>

#include "tmfreq/cli.h"

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    return tf_cli_main(argc, argv);
}
