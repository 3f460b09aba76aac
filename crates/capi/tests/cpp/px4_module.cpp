// The C++ a PX4-style module writes around the C library (the README's
// example; crates/capi/tests/c_library.rs compiles it with
// -std=c++17 -Wall -Wextra -Werror and runs it): a class that holds the
// handle, built once from the parameters, and calls
// dronegen_quadrotor_step_and_jacobians_f32 in its update, the prediction
// step of an EKF (x <- step(x, u, dt); F, G for P <- F P F^T + G Q G^T).

#include "dronegen.h"

#include <array>
#include <cstdio>

class QuadrotorPrediction {
public:
    static constexpr size_t NX = DRONEGEN_QUADROTOR_NX;
    static constexpr size_t NU = DRONEGEN_QUADROTOR_NU;

    QuadrotorPrediction() = default;
    QuadrotorPrediction(const QuadrotorPrediction &) = delete;
    QuadrotorPrediction &operator=(const QuadrotorPrediction &) = delete;
    ~QuadrotorPrediction() { dronegen_quadrotor_free_f32(_model); }

    // Once, at start (or on a parameter update): the airframe's parameters in
    // the order of DRONEGEN_QUADROTOR_NP (nullptr and 0: the defaults).
    bool init(const double *params, size_t count)
    {
        char msg[256];
        DronegenStatus status;
        DronegenQuadrotorF32 *model = dronegen_quadrotor_new_f32(params, count, &status, msg, sizeof msg);
        if (model == nullptr) {
            std::fprintf(stderr, "dronegen: %s\n", msg); // PX4_ERR in a module
            return false;
        }
        dronegen_quadrotor_free_f32(_model);
        _model = model;
        return true;
    }

    // Every control period: one RK4 step in place, with its Jacobians.
    bool update(const std::array<float, NU> &rotor_speeds, float dt)
    {
        const DronegenStatus status = dronegen_quadrotor_step_and_jacobians_f32(
            _model, _x.data(), NX, rotor_speeds.data(), NU, dt, _x.data(), NX, _F.data(), _F.size(), _G.data(),
            _G.size());
        if (status != DRONEGEN_OK) {
            std::fprintf(stderr, "dronegen: %s\n", dronegen_last_error());
            return false;
        }
        return true;
    }

    const std::array<float, NX> &state() const { return _x; }
    const std::array<float, NX * NX> &F() const { return _F; }

private:
    DronegenQuadrotorF32 *_model{nullptr};
    std::array<float, NX> _x{};
    std::array<float, NX * NX> _F{};
    std::array<float, NX * NU> _G{};
};

int main()
{
    QuadrotorPrediction prediction;
    std::array<double, DRONEGEN_QUADROTOR_NP> params{};
    if (dronegen_quadrotor_default_params(params.data(), params.size()) != DRONEGEN_OK) {
        return 1;
    }
    size_t m = 0;
    if (dronegen_quadrotor_param_index("m", &m) != DRONEGEN_OK) {
        return 1;
    }
    params[m] = -1.0; // refused, with the message
    if (prediction.init(params.data(), params.size())) {
        return 1;
    }
    if (!prediction.init(nullptr, 0)) {
        return 1;
    }
    // 100 steps of 10 ms with the rotors still: a free fall of 1 s, g t^2 / 2 = 4.9 m
    // down (NED: +p_d) at g t = 9.8 m/s, a little less with the drag.
    const std::array<float, QuadrotorPrediction::NU> still{};
    for (int k = 0; k < 100; ++k) {
        if (!prediction.update(still, 0.01f)) {
            return 1;
        }
    }
    const float p_d = prediction.state()[2], w = prediction.state()[8];
    std::printf("after 1 s of free fall: p_d = %.4f m, w = %.4f m/s, F[p_d, w] = %.4f s\n", p_d, w,
                prediction.F()[2 + QuadrotorPrediction::NX * 8]);
    if (!(p_d > 4.5f && p_d < 4.92f && w > 9.0f && w < 9.82f)) {
        return 1;
    }
    return prediction.update(still, -0.01f) ? 1 : 0; // a negative dt is refused
}
