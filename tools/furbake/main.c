/* main.c — furbake: the command-line front end. */
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "furbake: not yet\n");
    return 2;
}
