#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <random>
int main(){ std::mt19937_64 g(1); std::uniform_real_distribution<double> u(-40,10); double worst=0;
 for(int i=0;i<10000000;i++){ double x=u(g); Eigen::Array2d v(x, x*0.5); Eigen::Array2d r=v.exp(); double e=std::exp(x); double rel=std::abs(r[0]-e)/e; if(rel>worst) worst=rel;}
 printf("max rel err %.3g (ulp %.3g)\n", worst, worst/2.22e-16); }
