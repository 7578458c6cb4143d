/* Counts what each MPI rank sends, for bench.py's communication measurement: preloaded
   (LD_PRELOAD) into a LAMMPS run, it wraps the point-to-point sends and MPI_Allreduce
   through the MPI profiling interface and, at MPI_Finalize, writes one line per rank to
   $TLSPH_COMM_OUT.<rank>: point-to-point bytes and messages sent, allreduce calls and
   bytes. Build: mpicc -shared -fPIC -O2 comm_count.c -o comm_count.so */
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>

static long long p2p_bytes, p2p_msgs, red_calls, red_bytes;

static long long bytes_of(int count, MPI_Datatype type)
{
  int size = 0;
  PMPI_Type_size(type, &size);
  return (long long) count * size;
}

int MPI_Send(const void *buf, int count, MPI_Datatype type, int dest, int tag, MPI_Comm comm)
{
  p2p_bytes += bytes_of(count, type);
  p2p_msgs++;
  return PMPI_Send(buf, count, type, dest, tag, comm);
}

int MPI_Isend(const void *buf, int count, MPI_Datatype type, int dest, int tag, MPI_Comm comm,
              MPI_Request *req)
{
  p2p_bytes += bytes_of(count, type);
  p2p_msgs++;
  return PMPI_Isend(buf, count, type, dest, tag, comm, req);
}

int MPI_Sendrecv(const void *sbuf, int scount, MPI_Datatype stype, int dest, int stag,
                 void *rbuf, int rcount, MPI_Datatype rtype, int source, int rtag,
                 MPI_Comm comm, MPI_Status *status)
{
  p2p_bytes += bytes_of(scount, stype);
  p2p_msgs++;
  return PMPI_Sendrecv(sbuf, scount, stype, dest, stag, rbuf, rcount, rtype, source, rtag,
                       comm, status);
}

int MPI_Allreduce(const void *sbuf, void *rbuf, int count, MPI_Datatype type, MPI_Op op,
                  MPI_Comm comm)
{
  red_calls++;
  red_bytes += bytes_of(count, type);
  return PMPI_Allreduce(sbuf, rbuf, count, type, op, comm);
}

int MPI_Finalize(void)
{
  const char *out = getenv("TLSPH_COMM_OUT");
  int rank = 0;
  PMPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (out) {
    char path[4096];
    snprintf(path, sizeof path, "%s.%d", out, rank);
    FILE *f = fopen(path, "w");
    if (f) {
      fprintf(f, "%lld %lld %lld %lld\n", p2p_bytes, p2p_msgs, red_calls, red_bytes);
      fclose(f);
    }
  }
  return PMPI_Finalize();
}
