/*
 * Writers of the replay's files: cycles.jsonl, cycles.csv, summary.json,
 * summary.txt (formats agreed in the project's replay format notes; numbers
 * in fixed formats so that files are byte-identical across runs).
 */
#ifndef CORMP_REPLAY_OUTPUT_H
#define CORMP_REPLAY_OUTPUT_H

#include <stdio.h>

#include "replay.h"

void cormp_out_jsonl(FILE *f, const cormp_cycle_rec_t *r);
void cormp_out_csv_header(FILE *f);
void cormp_out_csv(FILE *f, const cormp_cycle_rec_t *r);
void cormp_out_summary_json(FILE *f, const cormp_replay_t *r);
void cormp_out_summary_txt(FILE *f, const cormp_replay_t *r);

/* Short names used in the files. */
const char *cormp_out_maneuver_str(int m);  /* "CLL" ... "STOP" */
const char *cormp_out_resource_str(int r);  /* "safety" ... "crowdedness" */

#endif /* CORMP_REPLAY_OUTPUT_H */
