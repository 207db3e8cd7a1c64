/* The rollsim subcommands: each takes its own argv (argv[0] is its name)
 * and returns the process exit status. */
#ifndef HOST_SIM_COMMANDS_H
#define HOST_SIM_COMMANDS_H

int cmd_simulate(int argc, char **argv);
int cmd_demo(int argc, char **argv);
int cmd_decode(int argc, char **argv);
int cmd_identify(int argc, char **argv);
int cmd_trace(int argc, char **argv);
int cmd_synth(int argc, char **argv);
int cmd_compare(int argc, char **argv);

#endif
