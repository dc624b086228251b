codegen_macros::robot! {
    robot DiffWithCastor {
        params { b = 0.05 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = 0.02 },
            left: fixed { alpha = pi/2, beta = 0, l = b, radius = 0.02 },
            rear: castor { alpha = pi, l = 0.04, d = 0, radius = 0.01 },
        }
    }
}

fn main() {}
