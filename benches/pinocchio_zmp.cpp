// Pinocchio's multibody ZMP per state, timed in C++ (built and run by benches/compare.py
// with g++ against the headers and libraries of the `pin` wheel; never committed built).
//
//   pinocchio_zmp URDF q.csv v.csv a.csv REPS OUT_ZMP.csv
//
// Per state: computeCentroidalMomentumTimeVariation (CoM c and the centroidal momentum rate
// about it) and the ZMP on z = 0: with f = dP/dt + m g e_z and the moment about the origin
// n = dL_c/dt + c x f, p = (-n_y / f_z, n_x / f_z) -- the formula of
// tests/test_multibody_pinocchio.py. Prints one JSON line: the median over REPS sweeps of
// the time per state (us), the minimum, and the state count; writes the ZMPs of one sweep.
#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<Eigen::VectorXd> read_csv(const char* path, Eigen::Index columns) {
    std::ifstream in(path);
    std::vector<Eigen::VectorXd> rows;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        std::stringstream cells(line);
        std::string cell;
        Eigen::VectorXd row(columns);
        Eigen::Index k = 0;
        while (std::getline(cells, cell, ',')) {
            if (k < columns) row[k] = std::strtod(cell.c_str(), nullptr);
            ++k;
        }
        if (k != columns) {
            std::fprintf(stderr, "%s: a row has %ld columns, expected %ld\n", path, (long)k, (long)columns);
            std::exit(2);
        }
        rows.push_back(row);
    }
    return rows;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 7) {
        std::fprintf(stderr, "usage: %s URDF q.csv v.csv a.csv REPS OUT_ZMP.csv\n", argv[0]);
        return 2;
    }
    pinocchio::Model model;
    pinocchio::urdf::buildModel(argv[1], pinocchio::JointModelFreeFlyer(), model);
    pinocchio::Data data(model);
    const auto q = read_csv(argv[2], model.nq);
    const auto v = read_csv(argv[3], model.nv);
    const auto a = read_csv(argv[4], model.nv);
    const int reps = std::atoi(argv[5]);
    const std::size_t n = q.size();
    if (n == 0 || v.size() != n || a.size() != n || reps < 1) {
        std::fprintf(stderr, "no states, or q, v, a of different lengths\n");
        return 2;
    }
    const double mg = pinocchio::computeTotalMass(model) * -model.gravity.linear()[2];
    std::vector<Eigen::Vector2d> zmp(n);

    auto sweep = [&]() {
        for (std::size_t k = 0; k < n; ++k) {
            pinocchio::computeCentroidalMomentumTimeVariation(model, data, q[k], v[k], a[k]);
            const Eigen::Vector3d& c = data.com[0];
            Eigen::Vector3d f = data.dhg.linear();
            f[2] += mg;
            const Eigen::Vector3d moment = data.dhg.angular() + c.cross(f);
            zmp[k] = Eigen::Vector2d(-moment[1] / f[2], moment[0] / f[2]);
        }
    };
    sweep();  // warm-up
    std::vector<double> per_state_us;
    for (int r = 0; r < reps; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        sweep();
        const auto t1 = std::chrono::steady_clock::now();
        per_state_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / double(n));
    }
    std::sort(per_state_us.begin(), per_state_us.end());
    std::ofstream out(argv[6]);
    out.precision(17);
    for (const auto& p : zmp) out << p[0] << "," << p[1] << "\n";
    std::printf("{\"median_us\": %.4f, \"min_us\": %.4f, \"states\": %zu, \"nq\": %d}\n",
                per_state_us[per_state_us.size() / 2], per_state_us.front(), n, int(model.nq));
    return 0;
}
